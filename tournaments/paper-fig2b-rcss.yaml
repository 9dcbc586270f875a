# Fig. 2(b) of Stone & Veloso (RoboCup-98) on the real RoboCup soccer server: the same five TPOT-RL
# configurations against the switching team, 160 training and 40 test games of ten minutes each, every
# game on its own rcssserver 19 (synch mode, the rcss-1998 preset written as its configuration; what it
# cannot express: docs/fidelity.md, "The real server"). A game takes about 9-10 s there (1,000 games: about
# 1.5 hours with --jobs 2 on two cores), against about 0.1 s in the core.
#
#   bash tools/bootstrap.sh rcssserver
#   .venv/bin/tpot-tournament tournaments/paper-fig2b-rcss.yaml --jobs 2 --out out/fig2b-rcss
#
# The same league as tournaments/paper-fig2b.yaml with server: rcssserver (or that file with
# --set server=rcssserver).
name: paper-fig2b-rcss
seed: 1998
preset: rcss-1998
server: rcssserver                 # every game on a fresh rcssserver (bash tools/bootstrap.sh rcssserver)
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
