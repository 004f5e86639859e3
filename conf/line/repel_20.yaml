# @package _global_
# Repel at the arbitrary 20 ms of Figure 2.
defaults:
  - override /method: repel
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 20
