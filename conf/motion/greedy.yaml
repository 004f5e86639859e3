# The greedy world's waypoint driver (docs/greedy-world.md sections 5, 6 and 10): the reference's motion with
# the driver's rules and constants. world=greedy selects it; any key can still be overridden (motion.*).
defaults:
  - reference
  - _self_

lookahead_radii: 2.3          # conflict distance 2.3 r = 9.2 (simple 3 r = 12)
evade_radius_radii: 2.3       # gap-seeking radius 9.2
evade_wait_probability: 0.9   # per evade evaluation while the aimed-at point is taken
evade_exit_probability: 0.75  # per evade evaluation once it may leave
conflict_commit_s: radius      # after a conflict: (sqrt(2 a r + v^2) - v) / (2 a) = 0.0372 s (original's default)
arrival_first: true               # a robot at rest on its waypoint arrives whatever is in its cone
commitment_evade_test_only: true  # during a commitment only the evade test runs
evade_test_needs_sight: true      # no conflict test and no stuck counting with nothing in sight
lookahead_floor_radii: 2.3        # look-ahead radius at least 9.2
horizon_floor_s: 0.05             # look-ahead horizon at least 0.05 s
stale_horizon_quirk: true         # the reference's stale horizon (its NaN path, "Measuring")
scaled_cruise_estimate: true      # frustrated acceleration and the goal shortened by tolerance / 3
evade_renews_commitment: true     # each evade step commits for (sqrt(2 a r + v^2) - v) / (2 a) = 0.0372 s
evade_exit_resnaps: true          # leaving evade snaps the current waypoint to the nearest
walls_alone_make_gap: true        # gap seeking turns for walls alone
