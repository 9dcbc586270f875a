# TPOT-RL with e = DT, |U| = 2, |W| = 1 (Fig. 2(b.2), the paper's best): the learned pass evaluator
# classifies each pass as a likely failure (0) or success (1), and W = {1} keeps only the successes.
include: tpot-u1.yaml
feature: dt
n_values: 2
W: [1]
pass_model: default                # tpot.passmodel's default decision tree
empty: random                      # B(s) empty: a random action ("estimate": the rough Q-values)
