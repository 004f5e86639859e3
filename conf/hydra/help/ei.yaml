# @package hydra.help
# `ei-run --help`: the app's own keys and groups instead of Hydra's stock text (`--hydra-help` still shows Hydra's).
app_name: ei-run
header: |-
  ei-run: simulate the Alphabet Soup warehouse for `replications` seeds of one configuration and write
  results.jsonl (one record per seed), run.log and, with render=png|gif, final.png / run.gif into the
  job's output folder. Every key below is a command-line override (key=value); -m sweeps comma lists.
footer: |-
  Examples:
    ei-run robots=60 seed=3                      one job, another fleet and seed
    ei-run method=repel method.duration_ms=200   one coordination method for every robot
    ei-run learner=stateless_q actions=paper_base
    ei-run world=greedy robots=40                the greedy world: waypoint routes, its allocator, 400-s warm-up
    ei-run -m robots=10,20,40 replications=5     a sweep: progress after each job, failed jobs listed
    ei-run -m +experiment=fig2                   a figure of the paper (then: ei-report multirun/fig2)
  Exit status: 0 done; 2 a configuration error (single run); 1 a sweep in which any job failed
  (each failed job leaves error.json in its folder).
  ei-plugins lists every method, learner, allocator and state feature with its parameters;
  docs/reproduction.md has every figure's command. Hydra's own options: ei-run --hydra-help.
template: |-
  ${hydra.help.header}

  == Top-level keys ==
    robots=20          fleet size
    seed=0             first seed; replication k uses seed + k
    replications=1     seeds simulated by this job (a sweep resumes the missing ones)
    jobs=1             processes for this job's replications
    duration=600.0     simulated seconds per replication
    window=300.0       the last `window` seconds are the measurement window
    warmup=0.0         unmeasured seconds before `duration` (statistics restart at its end)
    dt=reference       the reference's variable time step, or a fixed step in seconds
    render=none        none | png | gif: pictures of the first replication
    state=[]           state features of multistate_q: position, heading, task
    use_reflexes=true, use_kernel_learner=true   kernel fast paths (identical results)
    results_file=results.jsonl
    run_cache=null     a folder of finished replications jobs share (the experiments: multirun/run_cache)
    world_suffix=""    ends each experiment's folder (world=greedy: multirun/fig2_greedy)

  == Config groups (choose one with group=option; set a parameter with group.key=value) ==
  $APP_CONFIG_GROUPS

  == Resolved config (with the overrides given) ==
  $CONFIG

  ${hydra.help.footer}
