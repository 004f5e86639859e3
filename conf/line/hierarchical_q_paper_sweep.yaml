# @package _global_
# Hierarchical EI Q-learning of method class and parameter (section 4.2.2, Figures 5 and 8).
defaults:
  - override /method: original
  - override /learner: hierarchical_q
  - override /actions: paper_sweep

state: []
