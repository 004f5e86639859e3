# @package _global_
# Stateless EI Q-learning with best evade at 2000 ms instead of 200 ms (Figure 4).
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: paper_auc_be2000

state: []
