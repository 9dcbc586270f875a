# Fig. 2(b) of Stone & Veloso (RoboCup-98): five TPOT-RL configurations against the switching team,
# each trained for 160 ten-minute games and then tested for 40 games with its table frozen. The paper's
# scores over the 40 test games: |U| = 1 loses 139-127; e = DT, |W| = 1 wins 172-113; e = DT, W = U
# is between those; e = rand, |W| = 2 does noticeably worse than DT; e = heur worse than DT.
#
#   tpot-tournament tournaments/paper-fig2b.yaml --jobs 2
#
# e = DT needs the pass model (tpot.passmodel, its default tree). teams/tpot-rand-w1.yaml is the
# text's e = rand, |W| = 1 (lost 167-60) if you want a sixth pair.
name: paper-fig2b
seed: 1998
preset: rcss-1998
game_cycles: 6000
paper_figure: fig2b                # the report draws the paper's Fig. 2(b) as it drew it

teams:
  tpot-u1: teams/tpot-u1.yaml            # (b.1)
  tpot-dt-w1: teams/tpot-dt-w1.yaml      # (b.2)
  tpot-dt-wu: teams/tpot-dt-wu.yaml      # (b.3)
  tpot-rand-w2: teams/tpot-rand-w2.yaml  # (b.4)
  tpot-heur: teams/tpot-heur.yaml        # (b.5)
  switching: teams/switching.yaml

phases:
  training: {games: 160}
  evaluation: {games: 40}

pairings:
  pairs:
    - [tpot-u1, switching]
    - [tpot-dt-w1, switching]
    - [tpot-dt-wu, switching]
    - [tpot-rand-w2, switching]
    - [tpot-heur, switching]
repeats: 1
