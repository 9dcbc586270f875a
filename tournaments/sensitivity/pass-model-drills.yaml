# Sensitivity to the reconstructed drills that train the pass model (the paper gives their idea, not
# their layout): e = DT, |W| = 1 with a tree trained on drills without the pressing opponent (the
# default puts one within 1.5..4.5 m of the passer in 20% of them). tools/reproduce.py trains that tree
# (tpot-train-pass-dt --pressure 0) and points pass_model at it with --set.
name: sens-pass-model-drills
seed: 2006
preset: rcss-1998
game_cycles: 6000
teams:
  dt-w1-no-pressure: {include: ../teams/tpot-dt-w1.yaml}
  switching: ../teams/switching.yaml
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[dt-w1-no-pressure, switching]]
repeats: 3
