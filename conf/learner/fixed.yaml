# Always the same action: with no action set, the `method` group's method (the simulator's setting).
name: fixed
action: 0   # index into the action set
