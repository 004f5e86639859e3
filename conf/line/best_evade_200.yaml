# @package _global_
# Best evade at its area-under-curve parameter (section 4.2.1, Figures 3 and 4).
defaults:
  - override /method: best_evade
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 200
