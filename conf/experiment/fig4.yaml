# @package _global_
# Paper Figure 4: best evade 200 vs 2000 ms, alone and inside stateless EI (60 runs per point).
# Run the whole figure with: ei-run +experiment=fig4   (then: ei-report multirun/fig4)
defaults:
  - _self_
  - /line: best_evade_200   # each job's line, set by the sweep below; listed after _self_ so a line may override

duration: 600.0      # simulated seconds per run (paper: 10 minutes)
window: 300.0        # measured over the latter 5 minutes
replications: 60     # seeds per point (the paper's count)
run_cache: multirun/run_cache   # runs this figure shares with others are simulated once (docs/reproduction.md)

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/fig4${world_suffix}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}   # one stable folder per point, so a rerun resumes it
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, run_cache]
  sweeper:
    params:
      robots: 10,20,30,40,50,60,70,80,90,100
      line: best_evade_200,best_evade_2000,stateless_q_paper_auc,stateless_q_paper_auc_be2000
