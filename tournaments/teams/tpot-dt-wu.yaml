# TPOT-RL with e = DT and W = U (Fig. 2(b.3)): the DT's class still indexes the Q-table, but no action is
# filtered out.
include: tpot-dt-w1.yaml
W: [0, 1]
