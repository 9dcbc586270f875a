# The "typical RL" of the paper's section 5, as a baseline: independent Q-learning with bootstrapping,
# Q(s, a) += alpha (r + gamma max_a' Q(s', a') - Q(s, a)), each player over a coarse grid of its own
# position and the ball's (s' = its state at its next decision), with the same reward R, the same kick
# targets and the same exploration schedule as TPOT-RL.
kind: iql
grid: [6, 4]
alpha: 0.1
gamma: 0.9
schedule: [[0, 1.0], [40, 0.5], [80, 0.1], [120, 0.01]]
t_lim: 300
phi: 10.0
