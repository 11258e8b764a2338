from __future__ import annotations

import pytest
from pydantic import ValidationError

from camberline.service.api.settings import Settings


def test_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("HOST", "PORT", "WORKERS", "QUEUE", "CORS_ORIGINS"):
        monkeypatch.delenv(f"CAMBER_{name}", raising=False)
    settings = Settings()
    assert (settings.host, settings.port, settings.workers) == ("127.0.0.1", 8000, 2)
    assert settings.capacity == 2 + 4  # queue defaults to 2 x workers
    assert settings.max_body_bytes == 2 * 1024 * 1024
    assert settings.cors_origins == []


def test_environment_overrides(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CAMBER_WORKERS", "3")
    monkeypatch.setenv("CAMBER_QUEUE", "0")
    monkeypatch.setenv("CAMBER_TASK_TIMEOUT_S", "2.5")
    monkeypatch.setenv("CAMBER_CORS_ORIGINS", "https://a.example, https://b.example")
    settings = Settings()
    assert settings.workers == 3
    assert settings.capacity == 3
    assert settings.task_timeout_s == 2.5
    assert settings.cors_origins == ["https://a.example", "https://b.example"]


def test_arguments_win_over_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CAMBER_PORT", "9000")
    assert Settings(port=9100).port == 9100


def test_limits_of_a_computation() -> None:
    limits = Settings(task_timeout_s=6, max_grid_cells=1000, cost_scale=2).limits()
    assert limits.budget is not None
    assert (limits.budget.seconds, limits.budget.cells) == (2.0, 1000)  # a third of 6 s
    assert limits.cost.fmm_cell == 2 * Settings().limits().cost.fmm_cell
    assert Settings(cost_scale=0).limits().budget is None  # every computation admitted


@pytest.mark.parametrize("name, value", [("WORKERS", "0"), ("PORT", "70000"),
                                         ("TASK_TIMEOUT_S", "0"), ("QUEUE", "-1"),
                                         ("MAX_HEADER_BYTES", "100"), ("BODY_TIMEOUT_S", "0"),
                                         ("MAX_POINTS", "100001"), ("BATCH_LIMIT", "1001"),
                                         ("COST_SCALE", "-1")])
def test_rejects_nonsense(monkeypatch: pytest.MonkeyPatch, name: str, value: str) -> None:
    monkeypatch.setenv(f"CAMBER_{name}", value)
    with pytest.raises(ValidationError):
        Settings()
