# @package _global_
# Paper Figure 3: stateless EI over the area-under-curve best parameters (60 runs per point).
# Run the whole figure with: ei-run +experiment=fig3   (then: ei-report multirun/fig3)
defaults:
  - _self_
  - /line: original   # each job's line, set by the sweep below; listed after _self_ so a line may override

duration: 600.0      # simulated seconds per run (paper: 10 minutes)
window: 300.0        # measured over the latter 5 minutes
replications: 60     # seeds per point (the paper's count)
run_cache: multirun/run_cache   # runs this figure shares with others are simulated once (docs/reproduction.md)

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/fig3${world_suffix}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}   # one stable folder per point, so a rerun resumes it
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, run_cache]
  sweeper:
    params:
      robots: 10,20,30,40,50,60,70,80,90,100
      line: original,best_evade_200,repel_200,noise_500,aggression_2000,random_paper_auc,stateless_q_paper_auc
