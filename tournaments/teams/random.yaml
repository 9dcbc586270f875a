# The randomly passing team of Fig. 2(a): the learners' skills, and when it has the ball it kicks to one
# of its 8 targets chosen uniformly at random.
kind: random
