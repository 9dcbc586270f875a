# A hand-coded baseline: when it has the ball it kicks to the target nearest the opponent goal whose kick
# line is clear (heur >= 0.5), else to the clearest one. No learning.
kind: forward
