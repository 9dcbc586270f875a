# Fig. 2(a) of Stone & Veloso (RoboCup-98): TPOT-RL with |U| = 1 learning against the randomly passing
# team, over one long run of 160 ten-minute games (plot the cumulative goals from results.jsonl).
#
#   tpot-tournament tournaments/paper-fig2a.yaml
#
# The paper shows one run; --set repeats=8 plays eight independent ones (in parallel with --jobs).
name: paper-fig2a
seed: 1998
preset: rcss-1998
game_cycles: 6000
paper_figure: fig2a                # the report draws the paper's Fig. 2(a) as it drew it

teams:
  tpot-u1: teams/tpot-u1.yaml
  random: teams/random.yaml

phases:
  training: {games: 160}

pairings:
  pairs:
    - [tpot-u1, random]
repeats: 1
