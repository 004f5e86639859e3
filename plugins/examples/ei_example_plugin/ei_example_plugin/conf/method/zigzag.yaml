# Example plugin "zigzag": back away at angle_deg off the reverse heading, switching sides each decision.
name: zigzag
duration_ms: 200   # drive time, milliseconds
angle_deg: 60      # offset from the reverse heading, degrees (counter-clockwise first)
alternate: true    # false: always the same side (then the kernel runs it as a reflex)
