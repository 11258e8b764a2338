"""``camber compare NOMINAL MEASURED``: a measured section against its nominal, as a table, the
answer of ``POST /v1/camber/compare`` (``--json``) or a picture (``--png``) of the overlay and
the deviations. No FastAPI or pydantic.
"""

from __future__ import annotations

import argparse
import io
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import orjson
from PIL import Image, ImageDraw

import camberline

from ..answer import comparison_answer
from ..compute.compare import Comparison, comparison
from ..compute.task import NO_LIMITS, Section

__all__ = ["DEVIATIONS", "picture", "run", "table"]

DEVIATIONS = (("camber_deviation", "camber", (200, 40, 40)),
              ("thickness_deviation", "thickness", (40, 90, 200)),
              ("upper_deviation", "upper surface", (40, 150, 70)),
              ("lower_deviation", "lower surface", (150, 90, 20)))
"""The deviations plotted by :func:`picture`: the comparison's field, its label, its colour."""

_WIDTH, _OVERLAY, _PLOT, _PAD = 900, 360, 260, 36


def table(names: tuple[str, str], comparison: camberline.SectionComparison) -> str:
    """The comparison as aligned text lines: how the measured section sits, then the largest
    deviations along the chord.

    Examples
    --------
    >>> nominal = camberline.extract_camber(camberline.naca("2412", 120))
    >>> print(table(("a", "b"), camberline.compare_readings(nominal, nominal)).splitlines()[3])
      twist                  0.0000 deg
    """
    def largest(values: np.ndarray) -> str:
        inner = (comparison.chord_fraction >= 0.05) & (comparison.chord_fraction <= 0.95)
        found = np.where(inner & np.isfinite(values), values, 0.0)
        at = int(np.argmax(np.abs(found)))
        return f"{found[at]:+.5f} at {comparison.chord_fraction[at]:.3f}"

    def shift(vector: np.ndarray) -> str:
        return f"({vector[0]:+.6g}, {vector[1]:+.6g})"

    measured = comparison.measured
    rows = [
        ("leading edge shift", shift(comparison.le_shift)),
        ("trailing edge shift", shift(comparison.te_shift)),
        ("twist", f"{comparison.twist_deg:.4f} deg"),
        ("chord ratio", f"{comparison.chord_ratio:.6f}"),
        ("max camber delta", f"{comparison.max_camber_delta:+.5f}"),
        ("max thickness delta", f"{comparison.max_thickness_delta:+.5f}"),
        *((f"largest {label}", largest(getattr(comparison, field)))
          for field, label, _ in DEVIATIONS),
        ("measured noise", f"{measured.noise:.2e} chord ({measured.outline} outline)"),
        *(("warning", f"{warning.code}: {warning.detail}") for warning in comparison.warnings),
    ]
    width = max(len(label) for label, _ in rows)
    title = (f"{names[1]} against {names[0]}: measured minus nominal, each in its own chord "
             "frame (deviations: fractions of the nominal chord, 5-95 % chord; shifts: input "
             "units)")
    return "\n".join([title, *(f"  {label:<{width}}  {value}" for label, value in rows)])


def picture(comparison: camberline.SectionComparison) -> bytes:
    """A PNG: both outlines and camber lines in their own chord frames, one over the other
    (nominal grey, measured black), and below, the deviations along the chord, their scale
    exaggerated to fill the plot (over 5-95 % chord; the cuts at the very edges are steep).

    Examples
    --------
    >>> nominal = camberline.extract_camber(camberline.naca("2412", 120))
    >>> Image.open(io.BytesIO(picture(camberline.compare_readings(nominal, nominal)))).size
    (900, 505)
    """
    lines = []
    for result in (comparison.nominal, comparison.measured):
        frame = camberline.Frame(origin=result.leading_edge,
                                 axes=_axes(result.trailing_edge - result.leading_edge),
                                 scale=result.chord)
        lines.append((frame.to_local(result.contour), frame.to_local(result.camber)))
    every = np.vstack([np.vstack(pair) for pair in lines])
    (x0, y0), (x1, y1) = every.min(axis=0), every.max(axis=0)
    scale = min((_WIDTH - 2 * _PAD) / (x1 - x0), (_OVERLAY - _PAD) / max(y1 - y0, 1e-9))
    overlay = int(np.ceil((y1 - y0) * scale)) + _PAD
    image = Image.new("RGB", (_WIDTH, overlay + _PLOT + 3 * _PAD), "white")
    draw = ImageDraw.Draw(image)

    def at(points: np.ndarray) -> list[tuple[float, float]]:
        return [(_PAD + (x - x0) * scale, _PAD + (y1 - y) * scale) for x, y in points]

    for (outline, camber), colour in zip(lines, ((170, 170, 170), (0, 0, 0)), strict=True):
        draw.polygon(at(outline), outline=colour)
        draw.line(at(camber), fill=colour, width=2)
    top = overlay + 2 * _PAD
    x = comparison.chord_fraction
    inner = (x >= 0.05) & (x <= 0.95)
    curves = [(getattr(comparison, field), colour) for field, _, colour in DEVIATIONS]
    values = np.concatenate([[0.0], *(c[inner & np.isfinite(c)] for c, _ in curves)])
    lo, hi = float(values.min()), float(values.max())
    span = (hi - lo) or 1.0

    def plot(xs: np.ndarray, ys: np.ndarray) -> list[tuple[float, float]]:
        return [(_PAD + u * (_WIDTH - 2 * _PAD), top + (hi - v) / span * _PLOT)
                for u, v in zip(xs, np.clip(ys, lo, hi), strict=True)]

    draw.line(plot(np.array([0.0, 1.0]), np.zeros(2)), fill=(120, 120, 120))
    for ys, colour in curves:
        finite = np.isfinite(ys)
        draw.line(plot(x[finite], ys[finite]), fill=colour, width=2)
    draw.text((_PAD, top - 0.75 * _PAD), "deviations along the chord, measured minus nominal: "
              + ", ".join(label for _, label, _ in DEVIATIONS)
              + f" (from {lo:+.2e} to {hi:+.2e} chord)", fill=(0, 0, 0))
    draw.text((_PAD, 4), "nominal (grey) and measured (black) outlines and camber lines, each "
              "in its chord frame", fill=(0, 0, 0))
    buffer = io.BytesIO()
    image.save(buffer, format="PNG", optimize=True)
    return buffer.getvalue()


def _axes(direction: np.ndarray) -> np.ndarray:
    ux, uy = direction / np.hypot(*direction)
    return np.array([[ux, uy], [-uy, ux]])


def run(argv: Sequence[str]) -> int:
    """``camber compare`` with ``argv``; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="camber compare",
        description="A measured section against its nominal, as POST /v1/camber/compare "
        "gives it: each read in its own chord frame, measured minus nominal.")
    parser.add_argument("nominal", type=Path, help="the nominal section's .dat file")
    parser.add_argument("measured", type=Path, help="the measured section's .dat file")
    parser.add_argument("--json", action="store_true",
                        help="print the full answer, as POST /v1/camber/compare gives it")
    parser.add_argument("--png", type=Path, metavar="OUT.png",
                        help="write a picture of both sections and the deviations")
    parser.add_argument("--stations", type=int, default=camberline.COMPARISON_STATIONS,
                        metavar="N", help="cosine-spaced chord stations of the deviations "
                        f"(default {camberline.COMPARISON_STATIONS})")
    group = parser.add_argument_group("extraction options (as in POST /v1/camber), for both")
    for info in camberline.Options.info():  # as the core declares them (see camber -h)
        flag = "--" + info.name.replace("_", "-")
        default = "" if info.default is None else f" (default {info.default})"
        if info.choices is not None:
            group.add_argument(flag, choices=list(info.choices), default=info.default,
                               help=f"{info.help}{default}")
        elif info.bounds is not None:
            group.add_argument(flag, type=int, metavar="N", help=info.help)
        else:
            group.add_argument(flag, action="store_true", help=info.help)
    args = parser.parse_args(argv)
    extraction = camberline.Options(**{info.name: getattr(args, info.name)
                                       for info in camberline.Options.info()})
    sections = []
    for path in (args.nominal, args.measured):
        try:
            sections.append(Section(dat=camberline.decode_text(path.read_bytes())))
        except OSError as error:
            parser.error(f"cannot read {path}: {error.strerror}")
    try:
        found, timings = comparison(Comparison(*sections, extraction, stations=args.stations),
                                    NO_LIMITS)
    except camberline.CamberError as error:
        print(f"camber: {error.code}: {error.message}", file=sys.stderr)
        return 1
    if args.png:
        args.png.write_bytes(picture(found))
    if args.json:
        print(orjson.dumps(comparison_answer(found, timings),
                           option=orjson.OPT_INDENT_2).decode())
    else:
        print(table((args.nominal.name, args.measured.name), found))
    return 0
