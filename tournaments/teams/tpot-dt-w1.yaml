# TPOT-RL with e = DT, |U| = 2, |W| = 1 (Fig. 2(b.2), the paper's best): the learned pass evaluator
# classifies each pass as a likely failure (0) or success (1), and W = {1} keeps only the successes.
include: tpot-u1.yaml
feature: dt
n_values: 2
W: [1]
pass_model: default                # tpot.passmodel's default decision tree
# B(s) empty: the paper offers "either a random action ..., or rough Q-value estimates ... stored using
# sparse training data"; it never met the case (0 of 10,400 actions). The first, a random action (issue 29's
# main world: the earlier default, the rough estimates, had followed a pilot league's test scores).
# docs/reproduction.md has the rough estimates beside it, docs/claims-map.md both in every world.
empty: random
