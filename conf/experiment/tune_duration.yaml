# @package _global_
# Tune one fixed method's duration to maximise letters placed in the window, with Optuna (seeded TPE).
# A stronger baseline than the paper's area-under-curve choice (+experiment=auc), which picks a parameter
# from six fixed values by the area over all robot counts; this searches the whole range at one count.
# ei-run +experiment=tune_duration method=best_evade robots=50   (pip install -e '.[optuna]')
# Result: multirun/tune_duration/<method>/.../optimization_results.yaml (best_params, best_value).
defaults:
  - override /hydra/sweeper: optuna
  - override /method: repel   # any method with a duration_ms: best_evade, repel, noise, aggression
  - _self_

robots: 20
duration: 600.0      # the paper's 10 minutes, the latter 5 measured
window: 300.0
replications: 3      # seeds per trial; the trial's value is their mean letters_placed_window

hydra:
  mode: MULTIRUN
  sweep:
    dir: multirun/tune_duration${world_suffix}/${method.name}
    subdir: ${ei_safe_dirname:${hydra.job.override_dirname}}   # a duration tried again (or a rerun) resumes as already done
  job:
    config:
      override_dirname:
        exclude_keys: [experiment, replications, jobs, method, hydra.sweeper.n_trials]
  sweeper:
    direction: maximize
    study_name: tune_duration
    n_trials: 12
    n_jobs: 1          # trials asked at once; with hydra/launcher=joblib raise it (another trial sequence)
    sampler:
      seed: 0          # same seed, same settings: the same trials and the same best duration
    params:
      method.duration_ms: tag(log, int(interval(20, 2000)))   # the paper's 20..2000 ms range, log scale
