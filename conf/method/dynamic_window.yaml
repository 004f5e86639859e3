# Dynamic window (Fox et al.): drive the best collision-free reachable velocity towards the task goal for a
# fixed time; hold still for that time if every candidate collides.
name: dynamic_window
duration_ms: 200       # how long to drive the chosen velocity, milliseconds
window_s: 0.25         # reachable velocities: within max acceleration * window_s of the current one, seconds
horizon_s: 1.0         # candidates must touch nothing for this long (obstacles at constant velocity), seconds
headings: 32           # candidate headings over the full circle
speeds: 5              # candidate non-zero speeds per heading, up to the top speed
weight_goal: 1.0       # score weight: heading towards the task goal
weight_clearance: 1.0  # score weight: smallest gap to obstacles and walls over the horizon
weight_speed: 0.5      # score weight: speed
clearance_cap: 24.0    # gap beyond which clearance earns nothing more, map units
