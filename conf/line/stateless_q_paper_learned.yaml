# @package _global_
# Stateless EI Q-learning over the parameters hierarchical learning converged to (Figure 5).
defaults:
  - override /method: original
  - override /learner: stateless_q
  - override /actions: paper_learned

state: []
