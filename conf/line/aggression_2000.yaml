# @package _global_
# Aggression at its area-under-curve parameter (section 4.2.1, Figure 3).
defaults:
  - override /method: aggression
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 2000
