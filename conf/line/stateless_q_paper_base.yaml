# @package _global_
# Stateless EI Q-learning over the five base methods of Figure 2.
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: paper_base

state: []
