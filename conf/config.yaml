# ei-run: one Hydra job = one point of an experiment (a config), run for `replications` seeds.
defaults:
  - motion: reference
  - allocator: simple
  - method: original
  - learner: fixed
  - actions: none
  - reward: ei
  - _self_
  # After _self_ and the other groups: world=greedy sets its motion, allocator and warm-up (the command line
  # still overrides them).
  - world: alphabet_soup
  - override hydra/job_logging: ei   # plain console messages; the same, time-stamped, in run.log
  - override hydra/help: ei          # ei-run --help describes this app's keys and groups

state: []            # state features of multistate_q: any of position, heading, task (or {name: ..., params})
robots: 20            # fleet size
seed: 0               # first seed; replication k uses seed + k
replications: 1       # seeds per job (they share one Hydra start-up)
jobs: 1               # processes for the replications of this job (1 = in process)
duration: 600.0       # simulated seconds per replication
window: 300.0         # the last `window` seconds are the measurement window
warmup: 0.0           # simulated seconds before `duration`, unmeasured: every statistic restarts at its end
dt: reference         # reference: to the earliest robot or station event, in [1/60, 0.144] s; or a fixed step in seconds
use_reflexes: true    # let the kernel apply fixed methods' answers itself (identical results, faster)
use_kernel_learner: true  # let the kernel run stateless_q/multistate_q/hierarchical_q/random itself (identical results, faster)
render: none          # none | png | gif: a picture of the first replication
results_file: results.jsonl
run_cache: null       # a folder of finished replications that jobs share (relative: from where ei-run starts); the paper's experiments use multirun/run_cache
world_suffix: ""      # ends each experiment's folder name (multirun/fig2), so that each world's results land apart

hydra:
  job:
    chdir: true
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  callbacks:
    progress:   # every multirun: a line after each job, the failed jobs at the end, exit status 1 if any
      _target_: ei_framework.report.progress.SweepProgress
