# @package _global_
# A uniformly random choice among the area-under-curve methods (Figure 3).
defaults:
  - override /method: original
  - override /learner: random
  - override /actions: paper_auc

state: []
