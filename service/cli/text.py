"""Numbers as the command's tables print them."""

from __future__ import annotations

__all__ = ["ROUND_OFF", "shown"]

ROUND_OFF = 1e-9
"""Values below this share of their scale (a chord, a fraction of one, a degree) print as 0:
a symmetric section's camber of 1e-18, a centre at -6.95e-10 are round-off."""


def shown(value: float, spec: str, scale: float = 1.0) -> str:
    """``value`` formatted by ``spec``, 0 where it is round-off against ``scale`` (and never
    as -0).

    Examples
    --------
    >>> shown(-4.7e-19, ".4f"), shown(-6.95217e-10, ".6g", 1.2), shown(-0.00004, ".4f")
    ('0.0000', '0', '0.0000')
    >>> shown(0.0402, ".4f"), shown(-57.0, ".2f")
    ('0.0402', '-57.00')
    """
    if abs(value) < ROUND_OFF * abs(scale):
        value = 0.0
    text = format(value, spec)
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text
