# Episodes as tasks on Ray actors (mpl.jobs.executors.RayExecutor), eval.workers of them at a time.
# Inside a Ray job (hydra/launcher=ray) the actors go on that job's cluster and `address` is not used.
_target_: mpl.jobs.executors.RayExecutor
address: null        # null: start a local Ray instance for the job (ended with it); "auto", HOST:6379
                     # or ray://HOST:10001: an existing cluster
num_cpus: 1          # CPUs each episode actor reserves (fractions allowed)
temp_dir: null       # a local instance's session folder (default /tmp/ray); keep it short (socket paths)
max_restarts: 2      # times an episode runs again after its actor died (e.g. with its node), before it
                     # is recorded as failed
