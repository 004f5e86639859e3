# @package _global_
# Stateless EI Q-learning over relative directions (Figure 7).
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: relative

state: []
