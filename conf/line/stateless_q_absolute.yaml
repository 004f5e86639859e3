# @package _global_
# Stateless EI Q-learning over absolute directions (Figure 6).
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: absolute

state: []
