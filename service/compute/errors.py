"""What the compute layer raises, with no HTTP in it.

- :class:`PoolError`: the pool could not run a task (:class:`OverloadedError`,
  :class:`TaskTimeoutError`, :class:`WorkerLostError`); the task itself never failed.
- :class:`LimitError`: a task past a limit its caller set (:class:`TooManyPointsError`,
  :class:`TooManyTrianglesError`, :class:`TooCostlyError`), refused before its work.

The core's own refusals (:class:`camberline.CamberError`) pass through as they are. Whoever
calls the pool maps all three to answers of its own (:mod:`camberline.service.problems`
gives each a problem document). Every one pickles across the process boundary.
"""

from __future__ import annotations

__all__ = [
    "LimitError",
    "OverloadedError",
    "PoolError",
    "TaskTimeoutError",
    "TooCostlyError",
    "TooManyPointsError",
    "TooManyTrianglesError",
    "WorkerLostError",
]


class PoolError(Exception):
    """The pool could not run a task; the task itself never failed."""


class OverloadedError(PoolError):
    """Every slot is taken: refused at once, try again shortly."""


class TaskTimeoutError(PoolError):
    """The task ran past the time limit; its worker was killed and replaced."""


class WorkerLostError(PoolError):
    """The worker died during the task, none could be started, or the pool is closing."""


class LimitError(Exception):
    """A task past a limit its caller set: refused before its work, the message says which."""


class TooManyPointsError(LimitError):
    """More outline points than the limit."""


class TooManyTrianglesError(LimitError):
    """A mesh of more triangles than the limit."""


class TooCostlyError(LimitError):
    """The computation would not fit the budget (time or memory); the message says what to
    lower."""
