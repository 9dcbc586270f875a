# TPOT-RL with e = heur (Fig. 2(b.5)): the hand-coded obstruction-free index of the kick line
# (CMUnited-97), thresholded into failure (0) or success (1); W = {1}.
include: tpot-u1.yaml
feature: heur
n_values: 2
W: [1]
heur_threshold: 0.5
empty: random                      # B(s) empty (rare with heur): as for e = dt, a random action
