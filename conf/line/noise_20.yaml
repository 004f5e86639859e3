# @package _global_
# Noise at the arbitrary 20 ms of Figure 2.
defaults:
  - override /method: noise
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 20
