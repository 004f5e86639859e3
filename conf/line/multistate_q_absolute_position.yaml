# @package _global_
# Multi-state EI Q-learning over absolute directions, grid position as state (Figure 6).
defaults:
  - override /method: original
  - override /learner: multistate_q
  - override /actions: absolute

state: [position]
