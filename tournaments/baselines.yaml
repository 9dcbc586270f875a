# TPOT-RL against the usual approach in an opaque-transition domain (section 5 of the paper): each team
# trains 160 ten-minute games against the switching team and is then tested for 40 with learning frozen.
#   tpot-u1, tpot-dt-w1   TPOT-RL (|U| = 1; the learned pass feature with |W| = 1)
#   iql                   independent Q-learning bootstrapping from the next state, on a coarse grid
#   forward               always the clear target nearest the opponent goal (hand-coded, no learning)
#
#   tpot-tournament tournaments/baselines.yaml --jobs 2
#   python tools/plot_cumulative_goals.py out/baselines
name: baselines
seed: 5
preset: rcss-1998
game_cycles: 6000

teams:
  tpot-u1: teams/tpot-u1.yaml
  tpot-dt-w1: teams/tpot-dt-w1.yaml
  iql: teams/iql.yaml
  forward: teams/forward.yaml
  switching: teams/switching.yaml

phases:
  training: {games: 160}
  evaluation: {games: 40}

pairings:
  pairs:
    - [tpot-u1, switching]
    - [tpot-dt-w1, switching]
    - [iql, switching]
    - [forward, switching]
repeats: 3
