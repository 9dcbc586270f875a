# TPOT-RL with e = rand, |U| = 2, |W| = 2 (Fig. 2(b.4)): a feature without information, so nothing is
# filtered; the random value only splits the Q-table.
include: tpot-u1.yaml
feature: rand
n_values: 2
W: [0, 1]
