# @package _global_
# Paper Figure 7: relative directions (500 ms), random / stateless / stateful EI (10 runs per point).
# Run the whole figure with: ei-run +experiment=fig7   (then: ei-report multirun/fig7)
defaults:
  - _self_
  - /line: random_relative   # each job's line, set by the sweep below; listed after _self_ so a line may override

duration: 600.0      # simulated seconds per run (paper: 10 minutes)
window: 300.0        # measured over the latter 5 minutes
replications: 10     # seeds per point (the paper's count)
run_cache: multirun/run_cache   # runs this figure shares with others are simulated once (docs/reproduction.md)

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/fig7${world_suffix}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}   # one stable folder per point, so a rerun resumes it
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, run_cache]
  sweeper:
    params:
      robots: 10,20,30,40,50,60,70,80,90,100
      line: random_relative,stateless_q_relative,multistate_q_relative_position,multistate_q_relative_heading,multistate_q_relative_position_heading
