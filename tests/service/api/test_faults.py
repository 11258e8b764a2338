"""Faults against a real ``camber-service`` on loopback: a worker killed, a task over the time
limit, overload, SIGTERM under load, clients vanishing. Each scenario (``support/stress.py``) starts
its own server; a health probe runs beside each.

About 25 s in all (marked ``faults``: ``pytest -m "not faults"`` skips them). The overload
lasts 5 s here; ``bench/reliability.py`` runs it for 20 s and prints the figures.
"""

from __future__ import annotations

import signal

import pytest

from support import stress

pytestmark = pytest.mark.faults

HEALTHZ_LIMIT_S = 0.1
"""/healthz answers within this under overload, the promise the service makes."""
HEALTHZ_FAULT_LIMIT_S = 0.5
"""... and within this while a worker is killed, timed out, stopped or replaced: the server
process itself then restarts a worker, on a machine whose two cores are busy computing."""
MIB = 2**20


@pytest.mark.anyio
async def test_killed_worker_fails_its_request_only() -> None:
    figures = await stress.killed_worker()
    answers = figures.tally.answers
    # The killed worker's request, and nothing else: the quick stream and the two requests
    # sent at once afterwards (one per worker: capacity is back) all succeed.
    assert answers[503, "worker_lost"] == figures.fault_failures == 1
    assert answers[200, None] == figures.tally.sent - 1 > 20
    assert figures.tally.retry_after == {503: 1}
    assert figures.tally.transport_errors == 0
    assert figures.recovery_s < stress.RECOVERY_LIMIT_S
    assert figures.extra["restarts_lost"] == 1
    assert figures.healthz_max_s < HEALTHZ_FAULT_LIMIT_S


def test_task_over_the_time_limit_is_504_and_its_worker_replaced() -> None:
    figures = stress.task_over_time_limit()
    assert figures.tally.answers == {(504, "timeout"): 1, (200, None): 1}
    assert figures.tally.retry_after == {}  # the same request would time out again
    assert 1.0 <= figures.extra["answered_after_s"] < 2.0  # the limit + 1 s at most
    assert figures.extra["old_worker_alive"] == 0
    assert figures.extra["restarts_timeout"] == 1
    assert figures.recovery_s < stress.RECOVERY_LIMIT_S
    assert figures.healthz_max_s < HEALTHZ_FAULT_LIMIT_S


@pytest.mark.anyio
async def test_overload_at_twice_the_capacity() -> None:
    figures = await stress.overload(duration_s=5.0)
    tally = figures.tally
    assert set(tally.answers) == {(200, None), (503, "overloaded")}
    assert tally.count(200) > 50 and tally.count(503) > 50  # over capacity all along
    assert tally.retry_after == {503: tally.count(503)}
    assert (figures.fault_failures, tally.transport_errors) == (0, 0)
    assert figures.extra["healthz_failures"] == 0 and figures.extra["healthz_probes"] > 40
    assert figures.healthz_max_s < HEALTHZ_LIMIT_S
    # Flat: a warmed-up server does not grow with the requests it answers (thousands here).
    assert figures.extra["end_rss"] < figures.extra["start_rss"] + 16 * MIB


@pytest.mark.anyio
async def test_sigterm_lets_requests_in_flight_finish() -> None:
    figures = await stress.sigterm_under_load()
    assert figures.tally.answers == {(200, None): 4}
    assert figures.extra["exit_code"] == -signal.SIGTERM
    assert figures.extra["processes_below"] >= 3  # two workers, the fork server
    assert figures.extra["orphans"] == 0
    assert figures.healthz_max_s < HEALTHZ_FAULT_LIMIT_S


def test_client_vanishing_frees_its_slot() -> None:
    figures = stress.client_vanishing()
    # One worker, no queue: a slot still held would answer 503 until the slow task ended.
    assert figures.tally.answers == {(200, None): 2}
    assert figures.fault_failures == 0
    assert figures.recovery_s < stress.RECOVERY_LIMIT_S
    assert figures.extra["victim_alive"] == 0  # its computation was stopped
    assert figures.extra["restarts_cancelled"] == 1  # and only that one: no body, no task
    assert figures.healthz_max_s < HEALTHZ_FAULT_LIMIT_S
