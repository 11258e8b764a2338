"""Reliability report of the camber service on loopback (a script, not a test).

Runs the fault scenarios of ``support/stress.py`` against fresh ``camber-service``
processes on 127.0.0.1 and prints, for each, the requests sent, the answers by status and
code, the failures the fault caused, the time to recover, the peak resident memory of the
server and its workers, and the slowest ``/healthz`` answer meanwhile. The overload runs
at twice the capacity for ``--duration`` seconds (20 by default).

    .venv/bin/python bench/reliability.py [--duration 20]
"""

from __future__ import annotations

import argparse
import asyncio
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from support import stress

MIB = 2**20


def answers(tally: stress.Tally) -> str:
    """``status code: count`` for every kind of answer, most frequent first."""
    kinds = [f"{status} {code or 'ok'}: {n}" for (status, code), n in tally.answers.most_common()]
    if tally.transport_errors:
        kinds.append(f"transport errors: {tally.transport_errors}")
    return ", ".join(kinds)


def report(name: str, figures: stress.Figures, recovery: str) -> None:
    """Print one scenario's figures; ``recovery`` says what its recovery time measures."""
    print(f"\n{name}")
    print(f"  requests sent        {figures.tally.sent}")
    print(f"  answered             {answers(figures.tally)}")
    print(f"  with Retry-After     {dict(figures.tally.retry_after) or 'none'}")
    print(f"  failed by the fault  {figures.fault_failures}")
    print(f"  recovery             {figures.recovery_s:.3f} s ({recovery})")
    print(f"  peak RSS             {figures.peak_rss / MIB:.0f} MiB (server + workers)")
    print(f"  slowest /healthz     {1e3 * figures.healthz_max_s:.1f} ms")
    for key, value in figures.extra.items():
        shown = f"{value / MIB:.0f} MiB" if key.endswith("rss") else f"{value:g}"
        print(f"  {key:<20} {shown}")


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0,
                        help="seconds of overload at twice the capacity (default 20)")
    args = parser.parse_args(argv)
    if not 0 < args.duration <= 600:
        parser.error("--duration must be in (0, 600] seconds")

    scenarios: list[tuple[str, Callable[[], stress.Figures], str]] = [
        (f"overload: 12 clients on capacity 6 (2 workers + queue 4) for {args.duration:g} s",
         lambda: asyncio.run(stress.overload(args.duration)), "nothing to recover"),
        ("SIGKILL of the worker computing a slow request, quick requests streaming",
         lambda: asyncio.run(stress.killed_worker()), "kill -> both workers alive"),
        ("task over a 1 s time limit, one worker",
         stress.task_over_time_limit, "answer -> fresh worker"),
        ("SIGTERM with 2 requests running and 2 queued",
         lambda: asyncio.run(stress.sigterm_under_load()), "signal -> process exit"),
        ("client resets its connection mid-computation, then mid-body; 1 worker, no queue",
         stress.client_vanishing, "reset -> next 200"),
    ]
    for name, run, recovery in scenarios:
        report(name, run(), recovery)


if __name__ == "__main__":
    main()
