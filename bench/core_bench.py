"""Benchmark of the core pipeline over the UIUC sample (a script, not a test).

Prints the time per airfoil at default options (median, p95; one process, one thread), the
share of files on the medial axis within 1e-4 chord over 5-95 % chord, and the accuracy/time
table by grid resolution for fast marching, the heat equation and the paper's plain recipe.

    python bench/core_bench.py [--files DIR] [--resolutions 64 128 256] [--repeat 3]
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
import core  # noqa: E402
from support.truth import SAMPLE, medial_error, selig_sides  # noqa: E402


def load(folder: Path) -> list[tuple[str, np.ndarray]]:
    return [(p.name, core.read_dat(p.read_text(errors="replace")))
            for p in sorted(folder.glob("*.dat"))]


def run(airfoils: list[tuple[str, np.ndarray]], repeat: int, **options) -> dict[str, np.ndarray]:
    """Best-of-``repeat`` time and medial error per airfoil (NaN where it was refused)."""
    times, errors = [], []
    for _, points in airfoils:
        best, error = np.inf, np.nan
        try:
            for _ in range(repeat):
                start = time.perf_counter()
                result = core.extract_camber(points, **options)
                best = min(best, time.perf_counter() - start)
            error = medial_error(result, *selig_sides(points))
        except core.ContourError:
            best = np.nan
        times.append(best)
        errors.append(error)
    return {"time": np.array(times), "error": np.array(errors)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=Path, default=SAMPLE)
    parser.add_argument("--resolutions", type=int, nargs="+", default=[64, 96, 128, 192, 256])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    airfoils = load(args.files)
    print(f"{len(airfoils)} airfoils from {args.files}")

    default = run(airfoils, args.repeat)
    ms = 1e3 * default["time"]
    print(f"default options (fmm, automatic resolution, refined): median {np.median(ms):.2f} ms,"
          f" p95 {np.percentile(ms, 95):.2f} ms per airfoil; within 1e-4 chord: "
          f"{np.mean(default['error'] <= 1e-4):.1%} (median error "
          f"{np.median(default['error']):.1e}, max {default['error'].max():.1e})")

    print("\nby resolution (cells along the section's box)")
    print(f"{'recipe':<8}{'cells':>7}{'median ms':>11}{'p95 ms':>9}{'within 1e-4':>13}"
          f"{'median err':>12}{'p95 err':>10}{'refused':>9}")
    recipes = {"fmm": {"method": "fmm"}, "heat": {"method": "heat"},
               "plain": {"method": "fmm", "plain": True}}
    for name, options in recipes.items():
        for cells in args.resolutions:
            found = run(airfoils, 1 if name == "heat" else args.repeat, resolution=cells,
                        **options)
            ms, err = 1e3 * found["time"], found["error"]
            print(f"{name:<8}{cells:>7}{np.nanmedian(ms):>11.2f}{np.nanpercentile(ms, 95):>9.2f}"
                  f"{np.mean(err <= 1e-4):>13.1%}{np.nanmedian(err):>12.1e}"
                  f"{np.nanpercentile(err, 95):>10.1e}{np.isnan(err).sum():>9d}")


if __name__ == "__main__":
    main()
