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
world_suffix: _greedy       # experiments write to their own folders: multirun/fig2_greedy, ...

# The driver's conflict commitment comes with motion=greedy (motion.conflict_commit_s: radius, about 0.037 s);
# original takes it unless method.commit_s is given.
