"""Accuracy and time of camberline.blade_parameters over analytic blades (a script, not a test).

For outlines of several densities, with Gaussian scatter of several sizes (chords) and
rounded to a number of decimals, prints the worst error over the round-edged, Pritchard and
double-circular-arc blades of support.blades: metal angles, stagger, wedges (degrees), edge
radii and throat (%), and the camber line's turn at an edge circle's centre; then the time of
one call after extract_camber, and how the result's camber line meets each edge circle on the
densest clean outline (the miss at the centre in radii, the turn there).

    python bench/blade_bench.py [--points 600 300 200] [--scatter 0 1e-5 1e-4]
"""

from __future__ import annotations

import argparse
import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline  # noqa: E402
from support.blades import (  # noqa: E402
    PritchardParameters,
    angle_error,
    centre_figures,
    circular_arc,
    double_circular_arc,
    parabolic_arc,
    pritchard_blade,
    round_edged_blade,
    scattered,
)

FIELDS = ("inlet", "outlet", "stagger", "le wedge", "te wedge", "le r %", "te r %", "throat %",
          "turn")


def blades(n: int) -> list[tuple[str, object, float | None]]:
    """(name, blade, pitch): 12 circular arcs, 5 parabolic arcs (one with its inlet 80
    degrees off the chord), 3 Pritchard sections and 3 double circular arcs at about ``n``
    outline points."""
    cases = []
    for turning in (20, 60, 100, 130):
        for stagger in (0, 30, 60):
            arc = circular_arc(stagger + turning / 2, stagger - turning / 2)
            cases.append((f"circular {turning}/{stagger}", round_edged_blade(
                arc, le_radius=0.02, te_radius=0.01, le_wedge_deg=20, te_wedge_deg=8,
                max_thickness=0.12, n=n), None))
    for inlet, outlet, chord_angle in ((50, -30, 20), (10, -80, -20), (60, -60, 20),
                                       (70, 0, 30), (80, -10, 0)):
        cases.append((f"parabolic {inlet}/{outlet}", round_edged_blade(
            parabolic_arc(inlet, outlet, chord_angle), le_radius=0.025, te_radius=0.008,
            le_wedge_deg=30, te_wedge_deg=6, max_thickness=0.1, n=n), None))
    for inlet, outlet, tangential, unguided, half_wedge in ((35, -57, 0.591, 6.5, 9),
                                                            (0, -70, 0.9, 10, 9),
                                                            (45, -65, 0.3, 6.5, 12)):
        pitch = 2 * np.pi * 5.5 / 51
        model = PritchardParameters(
            radius=5.5, axial_chord=1.102, tangential_chord=tangential,
            unguided_turning_deg=unguided, inlet_angle_deg=inlet,
            inlet_half_wedge_deg=half_wedge, le_radius=0.031, outlet_angle_deg=outlet,
            te_radius=0.016, blades=51,
            throat=pitch * np.cos(np.radians(outlet)) - 0.032)
        cases.append((f"pritchard {inlet}/{outlet}", pritchard_blade(model, n=int(1.3 * n)),
                      model.pitch))
    for camber, thickness, stagger in ((20, 0.06, 10), (40, 0.08, 30), (60, 0.1, 45)):
        cases.append((f"dca {camber}", double_circular_arc(camber, thickness,
                                                          stagger_deg=stagger, n=n), None))
    return cases


def errors(blade, parameters: camberline.BladeParameters, result: camberline.CamberResult
           ) -> list[float]:
    if np.hypot(*(result.leading_edge - blade.leading_edge)) > 0.5:  # a symmetric DCA
        inlet, outlet = blade.outlet_angle_deg + 180, blade.inlet_angle_deg + 180
        stagger = blade.stagger_deg + 180
    else:
        inlet, outlet, stagger = blade.inlet_angle_deg, blade.outlet_angle_deg, blade.stagger_deg
    row = [angle_error(parameters.inlet_angle_deg, inlet),
           angle_error(parameters.outlet_angle_deg, outlet),
           angle_error(parameters.stagger_deg, stagger),
           abs(parameters.le_wedge_deg - blade.le_wedge_deg),
           abs(parameters.te_wedge_deg - blade.te_wedge_deg)]
    for circle, radius in ((parameters.le_circle, blade.le_radius),
                           (parameters.te_circle, blade.te_radius)):
        if radius is None:
            row.append(0.0 if circle is None else np.inf)
        else:
            row.append(np.inf if circle is None else 100 * abs(circle.radius / radius - 1))
    row.append(100 * abs(parameters.throat / blade.throat - 1) if blade.throat else 0.0)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, nargs="+", default=[600, 300, 200])
    parser.add_argument("--scatter", type=float, nargs="+", default=[0.0, 1e-5, 1e-4])
    parser.add_argument("--decimals", type=int, nargs="+", default=[6, 5])
    args = parser.parse_args()
    rng = np.random.default_rng(1234)
    header = f"{'outline':34s}" + "".join(f"{f:>10s}" for f in FIELDS) + "  swapped  ms/call"
    print("worst error over the blades (degrees; radii and throat in %); turn: the camber "
          "line's at an edge circle's centre (degrees); swapped: blades whose leading and "
          "trailing edge extract_camber exchanged (left out)")
    print(header)
    variants = [(n, s, None) for n in args.points for s in args.scatter[:1]]
    variants += [(args.points[0], s, None) for s in args.scatter[1:]]
    variants += [(args.points[0], 0.0, d) for d in args.decimals]
    figures = []
    for n, scatter, decimals in variants:
        worst, swapped, seconds, calls = np.zeros(len(FIELDS)), [], 0.0, 0
        for name, blade, pitch in blades(n):
            points = scattered(blade.outline, scatter, rng)
            if decimals is not None:
                points = np.round(points, decimals)
            result = camberline.extract_camber(points)
            start = time.perf_counter()
            parameters = camberline.blade_parameters(result, pitch=pitch)
            seconds, calls = seconds + time.perf_counter() - start, calls + 1
            if not name.startswith("dca") and np.hypot(
                    *(result.leading_edge - blade.leading_edge)) > 0.5:
                swapped.append(name)
                continue
            miss, turn = centre_figures(parameters, result)
            worst = np.maximum(worst, [*errors(blade, parameters, result), turn])
            if n == args.points[0] and not scatter and decimals is None:
                figures.append((name, miss, turn))
        label = f"{n} points, scatter {scatter:g}" + (f", {decimals} decimals" if decimals
                                                       is not None else "")
        print(f"{label:34s}" + "".join(f"{w:10.3f}" for w in worst)
              + f"  {len(swapped):7d}  {1e3 * seconds / calls:7.1f}")
    print(f"\ncamber line at the edge circles ({args.points[0]} points): miss at the centre "
          "(radii), turn there (degrees)")
    for name, miss, turn in figures:
        if name.startswith("dca"):
            continue
        print(f"  {name:22s} {miss:6.3f} {turn:7.2f}")


if __name__ == "__main__":
    main()
