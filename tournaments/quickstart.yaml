# The quickstart: two TPOT-RL teams learn against the random and the switching teams, then play with
# their tables frozen. Four runs of 40 short training games and 10 evaluation games; under a minute
# on two cores.
#
#   tpot-tournament tournaments/quickstart.yaml
#
# The exploration schedule is the paper's compressed four times (1 -> .5 -> .1 -> .01 over 30 games
# instead of 120), and a game is 5 minutes (3000 cycles) instead of 10.
name: quickstart
seed: 1
preset: rcss-1998
game_cycles: 3000

teams:
  tpot-u1:
    include: teams/tpot-u1.yaml
    schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]
  tpot-heur:
    include: teams/tpot-heur.yaml
    schedule: [[0, 1.0], [10, 0.5], [20, 0.1], [30, 0.01]]
  random: teams/random.yaml
  switching: teams/switching.yaml

phases:
  training: {games: 40}
  evaluation: {games: 10}

pairings:
  pairs:
    - [tpot-u1, random]
    - [tpot-u1, switching]
    - [tpot-heur, random]
    - [tpot-heur, switching]
repeats: 1

# The first run's first training game and last evaluation game are recorded (tools/replay.py, the report
# page's players); recording changes no result.
replays: {training: [0], evaluation: [-1], runs: [0]}
