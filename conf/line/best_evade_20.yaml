# @package _global_
# Best evade at the arbitrary 20 ms of Figure 2.
defaults:
  - override /method: best_evade
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 20
