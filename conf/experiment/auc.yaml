# @package _global_
# Paper section 4.2.1: every time-based method alone over durations 20..2000 ms, to choose each method's
# parameter by the area under its letters-vs-robots curve (ei-report --auc multirun/auc).
# The paper does not give the seed count of these runs; we use 10 (its smaller count) to keep the sweep short.
# Run with: ei-run +experiment=auc
defaults:
  - override /method: best_evade
  - override /learner: fixed
  - override /actions: none
  - _self_

duration: 600.0
window: 300.0
replications: 10
run_cache: multirun/run_cache   # runs this figure shares with others are simulated once (docs/reproduction.md)

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/auc${world_suffix}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, run_cache]
  sweeper:
    params:
      robots: 10,20,30,40,50,60,70,80,90,100
      method: best_evade,repel,noise,aggression
      method.duration_ms: 20,100,200,500,1000,2000
