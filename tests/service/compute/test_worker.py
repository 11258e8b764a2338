"""A worker's setup, run in this process."""

from __future__ import annotations

import os
import signal

import pytest

from camberline.service.compute import worker
from camberline.service.compute.threads import THREAD_VARIABLES


def test_initialize_pins_threads_and_lets_sigterm_kill(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in THREAD_VARIABLES:
        monkeypatch.setenv(name, "8")
    monkeypatch.setattr(os, "nice", lambda increment: 0)  # not this process: the test's
    previous = signal.getsignal(signal.SIGTERM)
    try:
        worker.initialize()
        assert all(os.environ[name] == "1" for name in THREAD_VARIABLES)
        assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
    finally:
        signal.signal(signal.SIGTERM, previous)
