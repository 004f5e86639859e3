# @package _global_
# GoThru (section 4.4): robots pass through each other, with the original method; the paper averaged 10 runs.
defaults:
  - override /method: original
  - override /learner: fixed
  - override /actions: none

world:
  gothru: true
replications: 10
