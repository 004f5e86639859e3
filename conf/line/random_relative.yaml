# @package _global_
# A uniformly random relative direction (Figure 7).
defaults:
  - override /method: original
  - override /learner: random
  - override /actions: relative

state: []
