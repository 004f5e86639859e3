# @package _global_
# A uniformly random choice among the five base methods of Figure 2.
defaults:
  - override /method: original
  - override /learner: random
  - override /actions: paper_base

state: []
