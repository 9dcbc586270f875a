# The frozen teams of the sim-to-server gap (docs/fidelity.md, "The real server"): each TPOT-RL feature
# trained for 40 six-thousand-cycle games against the switching team in the core, the quickstart's
# exploration schedule. Its tables/ are tools/rcss_gap.py's --tables (about 10 s with --jobs 2):
#
#   tpot-tournament tournaments/rcss-gap-training.yaml --out out/rcss-gap-training --jobs 2
#   python tools/calibrate.py --server rcssserver --tables out/rcss-gap-training/tables --games 20
name: rcss-gap-training
seed: 28
preset: rcss-1998
game_cycles: 6000
teams:
  tpot-u1: {include: teams/tpot-u1.yaml, schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]}
  tpot-heur: {include: teams/tpot-heur.yaml, schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]}
  tpot-dt-w1: {include: teams/tpot-dt-w1.yaml, schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]}
  tpot-rand-w2: {include: teams/tpot-rand-w2.yaml, schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]}
  switching: teams/switching.yaml
phases:
  training: {games: 40}
pairings:
  pairs: [[tpot-u1, switching], [tpot-heur, switching], [tpot-dt-w1, switching], [tpot-rand-w2, switching]]
