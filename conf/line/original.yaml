# @package _global_
# The simulator's own method, no learning (paper: original).
defaults:
  - override /method: original
  - override /learner: fixed
  - override /actions: none
