# @package _global_
# Stateless EI Q-learning over the area-under-curve methods (Figures 3-5).
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: paper_auc

state: []
