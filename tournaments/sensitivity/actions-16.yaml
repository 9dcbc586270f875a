# Sensitivity to the action set (Fig. 1(a) shows 8 markers; which ones is our reconstruction): 16 kick
# targets, the 8 of Fig. 1(a) first (so the first three are still the ones toward the opponent goal) and
# 8 more inside the pitch: the corners of both penalty areas, the penalty spot, the centre spot, and two
# points out wide in the opponents' half.
name: sens-actions-16
seed: 2003
preset: rcss-1998
game_cycles: 6000
teams:
  tpot-u1:
    include: ../teams/tpot-u1.yaml
    targets: &targets16
      - [52.5, 0]
      - [52.5, 34]
      - [52.5, -34]
      - [0, 34]
      - [0, -34]
      - [-52.5, 34]
      - [-52.5, -34]
      - [-52.5, 0]
      - [36, 20.16]
      - [36, -20.16]
      - [41.5, 0]
      - [0, 0]
      - [-36, 20.16]
      - [-36, -20.16]
      - [26, 28]
      - [26, -28]
  tpot-dt-w1: {include: ../teams/tpot-dt-w1.yaml, targets: *targets16}
  switching: ../teams/switching.yaml
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[tpot-u1, switching], [tpot-dt-w1, switching]]
repeats: 3
