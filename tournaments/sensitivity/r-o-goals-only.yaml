# Sensitivity of Fig. 2(b) to the reconstructed r_o table (Fig. 1(b) gives its shape, not its numbers):
# only goals count when the ball goes out; corner kicks, goal kicks and kick-ins give r_o = 0.
name: sens-r-o-goals-only
seed: 2001
preset: rcss-1998
game_cycles: 6000
teams:
  tpot-u1: {include: ../teams/tpot-u1.yaml, r_o: {corner: 0, goal_kick: 0, kick_in_own_end: 0, kick_in_their_end: 0}}
  tpot-dt-w1: {include: ../teams/tpot-dt-w1.yaml, r_o: {corner: 0, goal_kick: 0, kick_in_own_end: 0, kick_in_their_end: 0}}
  switching: ../teams/switching.yaml
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[tpot-u1, switching], [tpot-dt-w1, switching]]
repeats: 3
