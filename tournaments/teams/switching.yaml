# The "switching team" of Fig. 2(b): all its players on one side of the field; it passes up that side to
# the forwards, who shoot, and changes side periodically (0 = at each half). Its receiver is the most
# advanced teammate ahead that its pass model rates a likely success, as CMUnited's players chose theirs
# with their pass tree (docs/fidelity.md, "Players").
kind: switching
switch_interval_cycles: 0
passing: pass-model
pass_model: default
