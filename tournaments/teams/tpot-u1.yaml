# TPOT-RL with |U| = 1 (Fig. 2(a), Fig. 2(b.1)): e is constant, so the only state feature left is the
# player's position P(s); one Q-value per action and position.
kind: tpot-rl
feature: none
n_values: 1
W: [0]
alpha: 0.02                        # eq. (1)
exploration: epsilon
schedule: [[0, 1.0], [40, 0.5], [80, 0.1], [120, 0.01]]   # P(random action) by game, as in section 4
empty: random
t_lim: 300                         # cycles: 30 s
phi: 10.0
