# @package hydra.job_logging
# ei-run's job logging: plain messages on the console (errors on stderr, the rest on stdout) and the same
# messages with a time stamp in the job's run.log, beside its results.jsonl.
version: 1
formatters:
  plain:
    format: "%(message)s"
  stamped:
    format: "[%(asctime)s][%(levelname)s] %(message)s"
filters:
  below_warning:
    (): ei_framework.cli.log_setup.BelowLevel
    level: WARNING
handlers:
  out:
    class: logging.StreamHandler
    formatter: plain
    stream: ext://sys.stdout
    filters: [below_warning]
  err:
    class: logging.StreamHandler
    formatter: plain
    stream: ext://sys.stderr
    level: WARNING
  file:
    class: logging.FileHandler
    formatter: stamped
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
root:
  level: INFO
  handlers: [out, err, file]
disable_existing_loggers: false
