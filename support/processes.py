"""Processes as Linux's ``/proc`` shows them (state, page faults, CPU time, liveness,
descendants), and a task that tells which process ran it."""

from __future__ import annotations

import os
import time
from pathlib import Path

__all__ = ["alive", "cpu_seconds", "descendants", "page_faults", "pid_after", "process_state"]

_TICKS_PER_S = os.sysconf("SC_CLK_TCK")


def _stat_fields(pid: int) -> list[str]:
    # /proc/PID/stat after the command name, which may itself hold spaces and parentheses.
    return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()


def process_state(pid: int) -> str:
    """One-letter scheduler state of ``pid`` (R running, S sleeping, ...)."""
    return _stat_fields(pid)[0]


def page_faults(pid: int) -> int:
    """Minor page faults of process ``pid`` so far."""
    return int(_stat_fields(pid)[7])


def cpu_seconds(pid: int) -> float:
    """User and system CPU time of process ``pid`` so far, with that of its children it has
    waited for."""
    utime, stime, cutime, cstime = (int(f) for f in _stat_fields(pid)[11:15])
    return (utime + stime + cutime + cstime) / _TICKS_PER_S


def alive(pid: int) -> bool:
    """Whether ``pid`` exists and is not a zombie."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return process_state(pid) != "Z"


def descendants(pid: int) -> set[int]:
    """Every live process below ``pid``."""
    found: set[int] = set()
    todo = [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f"/proc/{parent}/task").iterdir():
            children = {int(c) for c in (task / "children").read_text().split()}
            todo.extend(children - found)
            found |= children
    return found


def pid_after(seconds: float) -> int:
    """This process's id, after holding it ``seconds``: a pool task that shows its worker.

    Light to import (a worker imports this module to run it), unlike the test helpers.
    """
    time.sleep(seconds)
    return os.getpid()
