# @package _global_
# Best evade at 2000 ms, worse alone than 200 ms (Figure 4).
defaults:
  - override /method: best_evade
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 2000
