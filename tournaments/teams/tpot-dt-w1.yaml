# TPOT-RL with e = DT, |U| = 2, |W| = 1 (Fig. 2(b.2), the paper's best): the learned pass evaluator
# classifies each pass as a likely failure (0) or success (1), and W = {1} keeps only the successes.
include: tpot-u1.yaml
feature: dt
n_values: 2
W: [1]
pass_model: default                # tpot.passmodel's default decision tree
# B(s) empty: the paper offers a random action or "rough Q-value estimates ... stored using sparse training
# data"; it never met the case (0 of 10,400 actions). Here the tree filters out all 8 kicks at about one
# decision in ten (mostly with an opponent within 4 m), so the choice matters: the rough estimates (the
# Q-values of the filtered actions, learned only from such decisions). docs/reproduction.md has the
# random variant beside it.
empty: estimate
