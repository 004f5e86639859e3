# @package _global_
# Multi-state EI Q-learning over relative directions, grid position as state (Figure 7).
defaults:
  - override /method: original
  - override /learner: multistate_q
  - override /actions: relative

state: [position]
