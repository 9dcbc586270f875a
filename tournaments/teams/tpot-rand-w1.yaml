# TPOT-RL with e = rand, |U| = 2, |W| = 1 (section 4's text: "loses 167-60"): actions are filtered out
# at random.
include: tpot-rand-w2.yaml
W: [1]
empty: random                      # B(s) empty (one decision in 256 with |W| = 1 of 2): as for e = dt
