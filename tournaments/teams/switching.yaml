# The "switching team" of Fig. 2(b): all its players on one side of the field; it passes up that side to
# the forwards, who shoot, and changes side periodically (0 = at each half).
kind: switching
switch_interval_cycles: 0
