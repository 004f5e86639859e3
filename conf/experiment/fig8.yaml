# @package _global_
# Paper Figure 8: hierarchical EI (60 runs per point) vs GoThru (its line sets the paper's 10 runs).
# Run the whole figure with: ei-run +experiment=fig8   (then: ei-report multirun/fig8)
defaults:
  - _self_
  - /line: hierarchical_q_paper_sweep   # each job's line, set by the sweep below; listed after _self_ so a line may override

duration: 600.0      # simulated seconds per run (paper: 10 minutes)
window: 300.0        # measured over the latter 5 minutes
replications: 60     # seeds per point (the paper's count)
run_cache: multirun/run_cache   # runs this figure shares with others are simulated once (docs/reproduction.md)

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/fig8${world_suffix}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}   # one stable folder per point, so a rerun resumes it
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, run_cache]
  sweeper:
    params:
      robots: 10,20,30,40,50,60,70,80,90,100
      line: hierarchical_q_paper_sweep,gothru_original
