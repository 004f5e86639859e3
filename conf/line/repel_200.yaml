# @package _global_
# Repel at its area-under-curve parameter (section 4.2.1, Figure 3).
defaults:
  - override /method: repel
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 200
