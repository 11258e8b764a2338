"""Process management, no HTTP: the compute pool, its workers, and the task they run.

Importing this package loads neither an HTTP library nor the core; the task
(:mod:`.task`) is imported by whoever sends it, and by the workers' fork server.
"""

from .errors import (
    LimitError,
    OverloadedError,
    PoolError,
    TaskTimeoutError,
    TooCostlyError,
    TooManyPointsError,
    TooManyTrianglesError,
    WorkerLostError,
)
from .pool import ComputePool, Restart, in_lanes, start_fork_server

__all__ = [
    "ComputePool",
    "LimitError",
    "OverloadedError",
    "PoolError",
    "Restart",
    "TaskTimeoutError",
    "TooCostlyError",
    "TooManyPointsError",
    "TooManyTrianglesError",
    "WorkerLostError",
    "in_lanes",
    "start_fork_server",
]
