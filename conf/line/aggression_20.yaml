# @package _global_
# Aggression at the arbitrary 20 ms of Figure 2.
defaults:
  - override /method: aggression
  - override /learner: fixed
  - override /actions: none

method:
  duration_ms: 20
