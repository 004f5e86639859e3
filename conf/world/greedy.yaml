# @package _global_
# The reference's greedy world (greedytaskallocation, docs/greedy-world.md): the simple example's warehouse
# on a waypoint graph, its driver (conf/motion/greedy.yaml), its own allocator and its 400-s warm-up.
# Command-line choices still win: world=greedy motion=reference, allocator.*, warmup=0, method=..., learner=...
defaults:
  - alphabet_soup@world     # every world key as in the simple example ...
  - override /motion: greedy
  - override /allocator: greedy_reference
  - _self_

world:
  layout: waypoints         # ... but buckets on the spots of the waypoint graph, robots routing along it

warmup: 400.0               # the reference's simulation_warmup_time: unmeasured, then every statistic restarts

# Not set here: the driver's conflict commitment, method.commit_s=0.0372281323269, (sqrt(2 a r + v^2) - v) / (2 a)
# with a = 100, r = 4, v = 50 (original's default is the simple example's 0.25 s). A world file cannot set one
# method's parameter without breaking every other method=..., and an experiment's line resets the method anyway.
