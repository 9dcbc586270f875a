# Sensitivity to the reconstructed formation (CMUnited's default was "433", its coordinates are ours):
# the learners play a 4-4-2 (m is still 11 positions); the switching team keeps its 4-3-3.
name: sens-formation-442
seed: 2004
preset: rcss-1998
game_cycles: 6000
teams:
  tpot-u1:
    include: ../teams/tpot-u1.yaml
    formation: &f442
      - [-50, 0]
      - [-35, 20]
      - [-35, 7]
      - [-35, -7]
      - [-35, -20]
      - [-10, 24]
      - [-10, 8]
      - [-10, -8]
      - [-10, -24]
      - [20, 8]
      - [20, -8]
  tpot-dt-w1: {include: ../teams/tpot-dt-w1.yaml, formation: *f442}
  switching: ../teams/switching.yaml
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[tpot-u1, switching], [tpot-dt-w1, switching]]
repeats: 3
