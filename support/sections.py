"""Request bodies of known cost: a NACA section as JSON coordinates, a turbine blade as a
``.dat`` file, and options that make its computation last."""

from __future__ import annotations

from typing import Any

import camberline

from .blades import Blade, PritchardParameters, pritchard_blade

__all__ = ["ADMIT_ALL", "PRITCHARD_SAMPLE", "SLOW_OPTIONS", "blade_dat", "naca_points"]

PRITCHARD_SAMPLE = PritchardParameters(
    radius=5.5, axial_chord=1.102, tangential_chord=0.591, unguided_turning_deg=6.5,
    inlet_angle_deg=35.0, inlet_half_wedge_deg=9.0, le_radius=0.031, outlet_angle_deg=-57.0,
    te_radius=0.016, blades=51, throat=0.337)
"""Pritchard's sample turbine section (92 degrees of turning, pitch 0.678), axial along +x."""

SLOW_OPTIONS: dict[str, Any] = {"method": "heat", "resolution": 2048}
"""Heat-method distance field on a fine grid: tens of seconds of one C call, for scenarios
that need a computation still running when they act (kill, time out, disconnect). A service
that admits by cost refuses it at once (too_costly): such a scenario runs one that admits
all (:data:`ADMIT_ALL`)."""
ADMIT_ALL: dict[str, str] = {"CAMBER_COST_SCALE": "0"}
"""The environment of a ``camber-service`` that admits every computation, however costly
(``cost_scale=0`` in its settings)."""


def naca_points(code: str = "4412", n: int = 160) -> list[list[float]]:
    """A NACA section, Selig order, as JSON-able coordinates."""
    return camberline.naca(code, n).tolist()


def blade_dat(parameters: PritchardParameters = PRITCHARD_SAMPLE, n: int = 300
              ) -> tuple[str, Blade]:
    """A Pritchard section as the text of a ``.dat`` file (eight decimals), and the blade."""
    blade = pritchard_blade(parameters, n)
    lines = "".join(f"{x:.8f} {y:.8f}\n" for x, y in blade.outline)
    return f"Pritchard turbine, {parameters.blades} blades\n{lines}", blade
