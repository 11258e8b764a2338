"""Process management, no HTTP: the compute pool, its workers, and the task they run.

Importing this package loads neither an HTTP library nor the core; the task
(:mod:`.task`) is imported by whoever sends it, and by the workers' fork server.
"""

from .pool import (
    ComputePool,
    OverloadedError,
    PoolError,
    Restart,
    TaskTimeoutError,
    WorkerLostError,
    in_lanes,
    start_fork_server,
)

__all__ = [
    "ComputePool",
    "OverloadedError",
    "PoolError",
    "Restart",
    "TaskTimeoutError",
    "WorkerLostError",
    "in_lanes",
    "start_fork_server",
]
