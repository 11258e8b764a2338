"""Request bodies of known cost: a NACA section as JSON coordinates, and options that make
its computation last."""

from __future__ import annotations

from typing import Any

import core

__all__ = ["SLOW_OPTIONS", "naca_points"]

SLOW_OPTIONS: dict[str, Any] = {"method": "heat", "resolution": 2048}
"""Heat-method distance field on a fine grid: tens of seconds of one C call, for scenarios
that need a computation still running when they act (kill, time out, disconnect)."""


def naca_points(code: str = "4412", n: int = 160) -> list[list[float]]:
    """A NACA section, Selig order, as JSON-able coordinates."""
    return core.naca(code, n).tolist()
