# Sensitivity to two choices of ours around the filter W: e = DT meeting an empty B(s) with the rough Q
# estimates of the filtered actions (the paper's second option) instead of a random action (its first, the
# shipped default), and the reconstructed threshold of e = heur's obstruction-free index (0.5 by default)
# at 0.3 and 0.7.
name: sens-empty-and-heur
seed: 2005
preset: rcss-1998
game_cycles: 6000
teams:
  dt-w1-empty-estimate: {include: ../teams/tpot-dt-w1.yaml, empty: estimate}
  heur-t03: {include: ../teams/tpot-heur.yaml, heur_threshold: 0.3}
  heur-t07: {include: ../teams/tpot-heur.yaml, heur_threshold: 0.7}
  switching: ../teams/switching.yaml
phases:
  training: {games: 160}
  evaluation: {games: 40}
pairings:
  pairs: [[dt-w1-empty-estimate, switching], [heur-t03, switching], [heur-t07, switching]]
repeats: 3
