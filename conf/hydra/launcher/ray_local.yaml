# @package hydra
# Ray on this machine only: an in-process Ray started by the sweep, listening on 127.0.0.1 alone, with no
# dashboard. `hydra/launcher=ray_local` (pip install -e '.[ray]'); docs/scaling.md says how to join a
# real cluster instead (hydra/launcher=ray). Packaged at `hydra` (not `hydra.launcher`) because it also
# registers the callback that sets Ray's local-only environment before Ray starts.
defaults:
  - ray@launcher
launcher:
  ray:
    init:
      address: local              # always start a new Ray, never join one already running here
      _node_ip_address: 127.0.0.1
      include_dashboard: false
      num_cpus: 2                 # this machine's cores; Ray runs as many jobs at once as fit
      log_to_driver: true         # the jobs' output (summaries, progress) comes back to the terminal
    remote:
      num_cpus: 1                 # CPUs one job reserves: match ei-run's jobs=N
callbacks:
  ray_local_only:
    _target_: ei_framework.launchers.ray_local.LocalOnlyRay
