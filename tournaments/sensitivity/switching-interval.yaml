# Sensitivity to the switching team's schedule (the paper: "periodically"; our default: at each half):
# it changes side every 1000 cycles (100 s), six times a game.
name: sens-switching-interval
seed: 2002
preset: rcss-1998
game_cycles: 6000
teams:
  tpot-u1: ../teams/tpot-u1.yaml
  tpot-dt-w1: ../teams/tpot-dt-w1.yaml
  switching: {include: ../teams/switching.yaml, switch_interval_cycles: 1000}
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[tpot-u1, switching], [tpot-dt-w1, switching]]
repeats: 3
