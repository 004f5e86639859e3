# @package _global_
# A uniformly random absolute direction (Figure 6).
defaults:
  - override /method: original
  - override /learner: random
  - override /actions: absolute

state: []
