# How robots drive, detect conflicts and evade: the reference's constants (sections 3, 7, 9).
cone_half_angle_rad: 1.2853981633974483  # pi/4 + 0.5: half-angle of the forward conflict cone
lookahead_radii: 3.0          # conflict distance in robot radii (12 map units)
evade_radius_radii: 3.0       # gap-seeking neighbourhood in robot radii
evade_wait_probability: 0.7   # per reference step: keep waiting while the goal is occupied
evade_exit_probability: 0.5   # per reference step: leave evade once allowed
reference_dt_s: 0.016666666666666666  # the step those probabilities are defined at
stuck_evaluations: 3          # move evaluations at speed 0 before the stuck rule fires
cruise_estimate_quirk: true   # reference bug in the braking-point estimate
float_velocity_quirk: true    # reference's single-precision motion: brakings can stop short of rest
quadtree_wait_quirk: true     # reference's evade wait test sees only discs in quadtree leaves near the robot
south_wall_quirk: true        # reference bug: y = 0 wall at bearing 3*pi/2 in gap seeking
conflict_walls: false         # count walls in the conflict test (the reference does not)
conflict_commit_s: 0.25       # section 9: the evade after a conflict drives blind this long (original's default)
# The greedy world's driver rules (conf/motion/greedy.yaml), here the simple example's.
arrival_first: false
commitment_evade_test_only: false
evade_test_needs_sight: false
lookahead_floor_radii: 3.0
horizon_floor_s: 0.001
stale_horizon_quirk: false
scaled_cruise_estimate: false
evade_renews_commitment: false
evade_exit_resnaps: false
walls_alone_make_gap: false
