"""Benchmark of measured sections, side by side with engeom (a script, not a test).

Prints, on the same sections:

- the noisy set: NACA 4412 with a 0.5 % blunt trailing edge (its base given without
  points), NACA 0012 and NACA 4424 at 200, 2,000 and 20,000 cosine-spaced points, Gaussian
  scatter of 2e-5 to 5e-4 chord, ordered, reversed and shuffled, each drawn with
  ``--seeds`` seeds of the scatter (7, 8, ...): for camberline at default
  options and for engeom (``pip install -e '.[bench]'``; it is given the points as they
  come, a shuffled cloud too), the share answered, the worst medial error over 5-95 % chord
  against the clean section's dense surfaces in scatters, the ends' worst offset from the
  clean section's ends in max(3 sigma, 0.2 % chord), and camberline's noise estimate over
  sigma;
- what a noisy section costs: camberline's time on it over its time on the same section
  without the scatter (in the same order, the two timed in turns), and engeom's times;
- sections with corners (a wedge with a base, flatbacks of NACA 0030 and 4412, 1 % and 3 %
  plates, a double wedge, a biconvex section), 2,000 points spaced evenly round each (their
  corners fall between points), scattered by 2e-5 to 5e-4 chord, four times ``--seeds``
  seeds, in order and shuffled: the share with both ends where the section's are (within
  max(3 sigma, 0.2 % chord)) and its base within 10 %;
- dense files printed to 5 and 6 decimals (NACA 4412, 2,000 to 20,000 points): answered,
  worst medial error (chords), time;
- the comparison of a measured NACA 4412 made from its nominal with known changes (camber
  +0.002 at 40 %, thickness x1.03, turned 0.3 degrees, moved, 2,000 points at 5e-5): how
  far twist, edge shifts, camber and thickness deviations are from the changes;
- with ``--alternatives``, the fits tried for the measured reading on 2,000 points, each
  resampled as the chosen one is and read smooth: worst medial error in scatters.

    python bench/measured_bench.py [--repeat 2] [--seeds 3] [--skip-engeom] [--alternatives]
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
sys.path.insert(0, str(Path(__file__).resolve().parent))
from core_bench import Answer, Engeom  # noqa: E402

import camberline  # noqa: E402
from support import shapes  # noqa: E402
from support.scans import (  # noqa: E402
    KINDS,
    ORDERS,
    added_camber,
    changed_naca,
    clean_section,
    kind_truth,
    rounded_naca,
    scanned,
)
from support.truth import checked_points, medial_errors, naca_truth  # noqa: E402

COUNTS = (200, 2000, 20000)
SIGMAS = (2e-5, 5e-5, 1e-4, 2e-4, 5e-4)
CORNERED_SIGMAS = (2e-5, 1e-4, 2e-4, 5e-4)


def timed(points: np.ndarray, repeat: int) -> tuple[camberline.CamberResult | str, float]:
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        try:
            result = camberline.extract_camber(points)
        except camberline.CamberError as error:
            return error.code, float("nan")
        best = min(best, time.perf_counter() - start)
    return result, best


def paired(noisy: np.ndarray, clean: np.ndarray, repeat: int
           ) -> tuple[camberline.CamberResult | str, float, float]:
    """A noisy section's answer and best time, and its clean twin's best time, taken in
    turns (the machine's speed drifts over seconds: only paired times compare)."""
    best_noisy = best_clean = np.inf
    result: camberline.CamberResult | str = ""
    for _ in range(repeat):
        start = time.perf_counter()
        camberline.extract_camber(clean)
        best_clean = min(best_clean, time.perf_counter() - start)
        start = time.perf_counter()
        try:
            result = camberline.extract_camber(noisy)
        except camberline.CamberError as error:
            return error.code, float("nan"), best_clean
        best_noisy = min(best_noisy, time.perf_counter() - start)
    return result, best_noisy, best_clean


def offsets(camber: np.ndarray, leading: np.ndarray, trailing: np.ndarray,
            truth: tuple[np.ndarray, np.ndarray]) -> float:
    """Worst medial error (chords) over 5-95 % chord of a camber line between its edges."""
    chord = float(np.hypot(*(trailing - leading)))
    along = (camber - leading) @ (trailing - leading) / chord**2
    return float(medial_errors(checked_points(camber, along), *truth, chord).max())


def ends(leading: np.ndarray, trailing: np.ndarray, clean: camberline.CamberResult) -> float:
    return max(np.hypot(*(leading - clean.leading_edge)),
               np.hypot(*(trailing - clean.trailing_edge)))


def noisy_set(repeat: int, seeds: int, engeom: Engeom | None) -> None:
    print(f"noisy sections ({seeds} seeds of the scatter each): share answered, worst medial "
          "error over 5-95 % chord (sigmas), worst end offset (in max(3 sigma, 0.2 % "
          "chord)), noise estimate / sigma; camberline | engeom, over the three kinds, three "
          "orders and the seeds")
    print(f"{'points':>7}{'sigma':>8} | {'answered':>9}{'offset':>8}{'ends':>7}{'estimate':>13}"
          f" | {'answered':>9}{'offset':>8}{'ends':>7}")
    costs: dict[int, list[float]] = {n: [] for n in COUNTS}
    engeom_times: dict[int, list[float]] = {n: [] for n in COUNTS}
    for n in COUNTS:
        cleans = {kind: camberline.extract_camber(clean_section(kind, n)) for kind in KINDS}
        for sigma in SIGMAS:
            ours, theirs = [], []
            for kind in sorted(KINDS):
                truth = kind_truth(kind)
                clean = cleans[kind]
                limit = max(3 * sigma, 2e-3)
                for order, seed in ((o, 7 + k) for o in ORDERS for k in range(seeds)):
                    points = scanned(clean_section(kind, n), sigma, order, seed)
                    result, seconds, clean_seconds = paired(
                        points, scanned(clean_section(kind, n), 0.0, order, seed), repeat)
                    if isinstance(result, str):
                        ours.append(None)
                    else:
                        ours.append((offsets(result.camber, result.leading_edge,
                                             result.trailing_edge, truth) / sigma,
                                     ends(result.leading_edge, result.trailing_edge, clean)
                                     / limit, result.noise / sigma))
                        costs[n].append(seconds / clean_seconds)
                    if engeom is not None:
                        answer: Answer = engeom.solve(points)
                        if answer.refused:
                            theirs.append(None)
                            continue
                        engeom_times[n].append(answer.seconds)
                        theirs.append((offsets(answer.camber, answer.leading, answer.trailing,
                                               truth) / sigma,
                                       ends(answer.leading, answer.trailing, clean) / limit))
            print(f"{n:>7}{sigma:>8.0e} | " + _row(ours, True) + " | "
                  + (_row(theirs, False) if engeom is not None else "skipped"))
    print("\ncost of the scatter: camberline's time on a noisy section over its time on the "
          "same clean one (same order); engeom's time per noisy section")
    for n in COUNTS:
        ratio = np.array(costs[n])
        line = (f"  {n:>6} points: ratio median {np.median(ratio):.2f}, max {ratio.max():.2f}, "
                f"{np.mean(ratio <= 3.0):.0%} within 3")
        if engeom_times[n]:
            line += f"; engeom median {1e3 * np.median(engeom_times[n]):.1f} ms"
        print(line)


def _row(found: list, estimates: bool) -> str:
    answered = [f for f in found if f is not None]
    share = f"{len(answered) / len(found):>9.0%}"
    if not answered:
        return share + f"{'-':>8}{'-':>7}" + (f"{'-':>13}" if estimates else "")
    worst = np.max([f[0] for f in answered])
    far = np.max([f[1] for f in answered])
    text = share + f"{worst:>8.2f}{far:>7.2f}"
    if estimates:
        low, high = (np.min([f[2] for f in answered]), np.max([f[2] for f in answered]))
        text += f"{low:>7.2f}-{high:<5.2f}"
    return text


def rounded_files(repeat: int) -> None:
    print("\ndense files printed to few decimals (NACA 4412): worst medial error (chords), "
          "noise read, time")
    truth = naca_truth("4412")
    for n in (2000, 4000, 10000, 20000):
        for decimals in (5, 6):
            result, seconds = timed(rounded_naca("4412", n, decimals), repeat)
            if isinstance(result, str):
                print(f"  {n:>6} points, {decimals} decimals: refused {result}")
                continue
            error = offsets(result.camber, result.leading_edge, result.trailing_edge, truth)
            print(f"  {n:>6} points, {decimals} decimals: {error:.1e}, noise "
                  f"{result.noise:.1e} ({result.outline}), {1e3 * seconds:.0f} ms")


def comparison() -> None:
    print("\nmeasured NACA 4412 against its nominal (camber +0.002 at 40 %, thickness x1.03, "
          "turned 0.3 deg, moved, 2,000 points at 5e-5), five seeds: errors against the "
          "changes made (limits: 0.02 deg, 5e-4, 2e-4, 4e-4)")
    nominal = camberline.naca("4412", 200)
    turn = np.radians(0.3)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    worst = np.zeros(4)
    for seed in range(5):
        found = camberline.compare_sections(nominal, changed_naca("4412", 2000, seed=seed))
        x = found.chord_fraction
        inside = (x >= 0.05) & (x <= 0.95)
        thickness = camberline.sample_stations(found.nominal, x).thickness
        shifts = max(np.hypot(*(shift - (rotation @ edge + [0.05, -0.02] - edge)))
                     for shift, edge in ((found.le_shift, found.nominal.leading_edge),
                                         (found.te_shift, found.nominal.trailing_edge)))
        worst = np.maximum(worst, [
            abs(found.twist_deg - 0.3), shifts,
            np.abs(found.camber_deviation - added_camber(x))[inside].max(),
            np.abs(found.thickness_deviation - 0.03 * thickness)[inside].max()])
    print(f"  twist {worst[0]:.4f} deg, shifts {worst[1]:.1e}, camber {worst[2]:.1e}, "
          f"thickness {worst[3]:.1e}")


def alternatives() -> None:
    """The fits tried for the runs between the measured points' corners, each put in the
    chosen one's place (same corners, joins and resampling, the same reading after)."""
    from scipy.interpolate import BSpline, make_smoothing_spline, splprep

    from camberline import measured

    chosen = measured._fit_run

    def run_of(spline: BSpline, s: np.ndarray, points: np.ndarray) -> measured._Run:
        length = float(_arc_length(spline(np.linspace(s[0], s[-1], 8 * len(points))))[-1])
        return measured._Run(measured._rescaled(spline, s[0], s[-1], length), points, length)

    def by_splprep(points: np.ndarray, noise: float) -> measured._Run:
        # FITPACK's smoothing spline over the arc length of the points' running mean, its
        # smoothing condition s = 2 m sigma^2 (two coordinates).
        if len(points) < 8:
            return chosen(points, noise)
        s = _arc_length(measured._running_mean(points, 5))
        (knots, coefficients, degree), _ = splprep(points.T, u=s, s=2 * len(points) * noise**2)
        return run_of(BSpline(knots, np.column_stack(coefficients), degree), s, points)

    def by_gcv(points: np.ndarray, noise: float) -> measured._Run:
        # A cubic smoothing spline per coordinate over the same arc length, its penalty
        # chosen by generalised cross-validation (the scatter not used).
        if len(points) < 8:
            return chosen(points, noise)
        s = _arc_length(measured._running_mean(points, 5))
        s = s + 1e-9 * s[-1] * np.arange(len(s)) / len(s)
        x, y = (make_smoothing_spline(s, points[:, k]) for k in range(2))
        return run_of(BSpline(x.t, np.column_stack([x.c, y.c]), 3), s, points)

    print("\nfits tried for the runs between measured points' corners (2,000 points, ordered):"
          " worst medial error over 5-95 % chord in scatters, and time per section")
    methods = {"penalised B-spline, Cp (chosen)": chosen,
               "FITPACK splprep, s = 2 m sigma^2": by_splprep,
               "smoothing spline by GCV": by_gcv}
    try:
        for kind in ("cambered", "sharp", "thick"):
            truth = kind_truth(kind)
            for sigma in (2e-5, 1e-4, 5e-4):
                points = scanned(clean_section(kind, 2000), sigma, "ordered")
                cells = []
                for fit in methods.values():
                    measured._fit_run = fit
                    start = time.perf_counter()
                    try:
                        result = camberline.extract_camber(points)
                    except camberline.CamberError as error:
                        cells.append(f"{error.code:>6}")
                        continue
                    except ValueError:  # GCV: "Seems like the problem is ill-posed"
                        cells.append("ill-posed")
                        continue
                    error = offsets(result.camber, result.leading_edge,
                                    result.trailing_edge, truth)
                    cells.append(f"{error / sigma:5.2f} "
                                 f"{1e3 * (time.perf_counter() - start):4.0f} ms")
                print(f"  {kind:9s}{sigma:8.0e}  " + "  ".join(
                    f"{name}: {cell}" for name, cell in zip(methods, cells, strict=True)))
    finally:
        measured._fit_run = chosen


def _arc_length(points: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])


def _cornered_kinds() -> dict[str, tuple[np.ndarray, float, np.ndarray]]:
    """The cornered kinds: outline (its leading edge at the origin), base width (input units;
    0 for a sharp tail) and trailing edge (the tail's tip or the base's middle)."""
    kinds = {"wedge with a 10 % base": (shapes.wedge_with_base(0.1), 0.1, [1.0, 0.0]),
             "plate 1 %": (shapes.square_plate(0.01), 0.01, [1.0, 0.0]),
             "plate 3 %": (shapes.square_plate(0.03), 0.03, [1.0, 0.0]),
             "double wedge 8 %": (shapes.double_wedge(0.08), 0.0, [1.0, 0.0]),
             "biconvex 6 %": (shapes.biconvex(0.06, 200), 0.0, [1.0, 0.0])}
    for code, cut in (("0030", 0.8), ("4412", 0.9)):
        outline, base = shapes.flatback(code, cut, 400)
        # The base's corners: the outline's farthest points up and down the tail.
        corners = outline[[np.argmax(outline[:, 0] + outline[:, 1]),
                           np.argmax(outline[:, 0] - outline[:, 1])]]
        kinds[f"flatback NACA {code} at {100 * cut:.0f} %"] = (outline, base, corners.mean(axis=0))
    return {name: (outline, base, np.asarray(tail)) for name, (outline, base, tail)
            in kinds.items()}


def cornered_set(seeds: int) -> None:
    """Sections with corners, spaced evenly (their corners between points), scattered: the
    share whose ends lie within max(3 sigma, 0.2 % chord) of the section's own (its nose,
    its tail's tip or its base's middle; either way round for a plate, a double wedge and a
    biconvex section, whose ends are alike) and whose te_thickness is its base's within 10 %
    (or 6 sigma)."""
    print(f"\nsections with corners (2,000 points spaced evenly round each, {seeds} seeds, in "
          "order and shuffled): share with both ends within max(3 sigma, 0.2 % chord) of "
          "theirs and the base within 10 %")
    print(f"{'':>28}" + "".join(f"{sigma:>9.0e}" for sigma in CORNERED_SIGMAS))
    for name, (outline, base, tail) in _cornered_kinds().items():
        truth = np.array([[0.0, 0.0], tail])
        chord = float(np.hypot(*tail))
        alike = name.startswith(("plate", "double wedge", "biconvex"))
        points = shapes.evenly(outline, 2000)
        shares = []
        for sigma in CORNERED_SIGMAS:
            limit, right, count = max(3 * sigma, 2e-3) * chord, 0, 0
            for seed in range(seeds):
                rng = np.random.default_rng(seed)
                noisy = points + rng.normal(0.0, sigma * chord, points.shape)
                for sent in (noisy, rng.permutation(noisy)):
                    count += 1
                    try:
                        result = camberline.extract_camber(sent)
                    except camberline.CamberError:
                        continue
                    found = np.array([result.leading_edge, result.trailing_edge])
                    off = np.hypot(*(found - truth).T).max()
                    if alike:
                        off = min(off, np.hypot(*(found[::-1] - truth).T).max())
                    te = result.te_thickness * result.chord
                    right += off <= limit and abs(te - base) <= max(0.1 * base, 6 * sigma)
            shares.append(f"{right / count:>9.0%}")
        print(f"{name:>28}" + "".join(shares))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=30.0)
    parser.add_argument("--skip-engeom", action="store_true")
    parser.add_argument("--alternatives", action="store_true")
    args = parser.parse_args()
    engeom = None if args.skip_engeom else Engeom(args.timeout)
    try:
        noisy_set(args.repeat, args.seeds, engeom)
    finally:
        if engeom is not None:
            engeom.close()
    cornered_set(args.seeds * 4)
    rounded_files(args.repeat)
    comparison()
    if args.alternatives:
        alternatives()


if __name__ == "__main__":
    main()
