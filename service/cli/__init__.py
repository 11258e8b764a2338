"""The ``camber`` command: one file, a folder on the compute pool, or a folder sent to a
running service (``--url``); the camber surface of a wing or blade on the compute pool.

This front imports neither the core nor anything else heavy, so that the fork server of a
batch's workers imports the core while this process does the same.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``camber`` with ``argv`` (default: the command line); returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] in (["batch"], ["surface"]):
        # Idle if the batch goes to a service (--url): a background import, nothing more.
        from ..compute import start_fork_server, worker

        start_fork_server(worker.PRELOAD)
    from .command import main as run

    return run(argv)
