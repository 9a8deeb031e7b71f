# Episodes in local worker processes (mpl.jobs.executors.LocalExecutor): eval.workers of them, spawned
# once and kept for the next job of a sweep; they end with the process that started them. With
# one worker (and no faults.crash) the episodes run in the job's own process instead.
_target_: mpl.jobs.executors.LocalExecutor
max_restarts: 2      # times an episode runs again after its worker died, before it is recorded as failed
