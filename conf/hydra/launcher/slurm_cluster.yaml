# @package hydra.launcher
# An example SLURM cluster (hydra/launcher=slurm_cluster; pip install -e '.[cluster]'). Copy it, set your
# partition and limits, and check it first with hydra/launcher=submitit_local (docs/scaling.md).
defaults:
  - submitit_slurm
partition: cpu
cpus_per_task: 4        # give ei-run jobs=4: the job's seeds run in 4 processes
mem_gb: 4
timeout_min: 60         # a Figure 2 job (60 seeds of 600 s, up to 100 robots) is minutes, not hours
array_parallelism: 64   # how many jobs SLURM may run at once
submitit_folder: ${hydra.sweep.dir}/.submitit/%j   # must be on a file system every node sees
