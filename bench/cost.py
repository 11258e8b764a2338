"""Calibration of the service's cost model on this machine (a script, not a test).

Times ``camberline.extract_camber`` from the moment the grid is laid out, the
moment the service weighs a computation, over sections from thin to round, both methods, a
rising resolution (each series stops past ``--max-seconds``), and outlines of up to 20,000
points; fits the coefficients of
:class:`camberline.service.compute.cost.CostModel` as the 0.9-expectile of the times (so that the
model over- rather than under-estimates) and prints them, how far the measured times are
from the fit and from the committed model, the factor to give ``CAMBER_COST_SCALE`` here,
and the memory a worker holds per grid cell.

    .venv/bin/python bench/cost.py [--max-seconds 2.5]
"""

from __future__ import annotations

import os

for _variable in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_variable] = "1"  # one core per worker, as in the service

import argparse  # noqa: E402
import itertools  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Iterator, Sequence  # noqa: E402
from dataclasses import dataclass, fields  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from scipy.optimize import nnls  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline  # noqa: E402
from camberline import GridPlan, Method  # noqa: E402
from camberline.service.compute.cost import REFERENCE, CostModel, Work, features  # noqa: E402
from camberline.service.compute.heap import keep_heap  # noqa: E402

EXPECTILE = 0.9
SHORTEST_S = 0.05
"""Runs shorter than this are timed but left out of the fit: admission is about long ones."""
RESOLUTIONS = (128, 192, 256, 384, 512, 768, 1024, 1536, 2048, 3072, 4096)


def _ellipse(aspect: float, n: int = 400) -> np.ndarray:
    angle = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.column_stack([np.cos(angle), aspect * np.sin(angle)])


SECTIONS = {
    "NACA 0006": camberline.naca("0006", 160),
    "NACA 0012": camberline.naca("0012", 160),
    "NACA 4412": camberline.naca("4412", 160),
    "NACA 9410": camberline.naca("9410", 160),
    "NACA 0024": camberline.naca("0024", 160),
    "ellipse 2:1": _ellipse(0.5),
    "circle": _ellipse(1.0),
}


@dataclass(frozen=True)
class Run:
    """One timed computation."""

    section: str
    work: Work
    resolution: int
    seconds: float


def timed(section: str, points: np.ndarray, method: Method, resolution: int | None
          ) -> Run | None:
    """Seconds from the grid's plan to the answer; None if the pipeline refuses."""
    plans: list[tuple[GridPlan, float]] = []
    try:
        result = camberline.extract_camber(
            points, method=method, resolution=resolution,
            admit=lambda plan: plans.append((plan, time.perf_counter())))
    except camberline.ContourError:
        return None
    finished = time.perf_counter()
    plan, planned = plans[0]
    return Run(section, Work.of(plan, method), result.resolution, finished - planned)


def runs(max_seconds: float) -> Iterator[Run]:
    """Every measurement: each series up the resolutions until the next run would take over
    ``max_seconds`` (the time grows as the resolution squared, to the fourth for the heat
    equation, whose steps grow with it too)."""
    for section, points in SECTIONS.items():
        for method in Method:
            power = 4 if method is Method.HEAT else 2
            for resolution, following in itertools.pairwise(RESOLUTIONS):
                if (run := timed(section, points, method, resolution)) is None:
                    continue  # no ridge on this grid (the circle's medial axis is a point)
                yield run
                if run.seconds * (following / resolution) ** power > max_seconds:
                    break
    for count in (2000, 5000, 10_000, 20_000):  # the refinement against many outline points
        yield from filter(None, [timed(f"NACA 0012 x{count}", camberline.naca("0012", count),
                                       Method.FMM, 256)])


def expectile_fit(x: np.ndarray, seconds: np.ndarray) -> np.ndarray:
    """Non-negative coefficients whose relative errors are an ``EXPECTILE``-expectile: runs
    above the fit weigh ``EXPECTILE``, runs below it ``1 - EXPECTILE``."""
    relative = x / seconds[:, None]
    weights = np.ones(len(seconds))
    for _ in range(50):
        root = np.sqrt(weights)
        coefficients, _ = nnls(relative * root[:, None], root)
        above = relative @ coefficients < 1.0
        if np.array_equal(weights, new := np.where(above, EXPECTILE, 1.0 - EXPECTILE)):
            break
        weights = new
    return coefficients


def ratios(model: CostModel, measured: Sequence[Run]) -> np.ndarray:
    """Measured over estimated seconds, per run."""
    return np.array([run.seconds / model.seconds(run.work) for run in measured])


def describe(name: str, values: np.ndarray) -> str:
    q10, q50, q90 = np.quantile(values, [0.1, 0.5, 0.9])
    return (f"{name:<26} measured/estimated: q10 {q10:.2f}  median {q50:.2f}  q90 {q90:.2f}  "
            f"max {values.max():.2f}")


def bytes_per_cell(method: str, resolution: int) -> tuple[int, float]:
    """Grid cells and the growth of the resident memory at its peak, per cell, of one
    computation of the 2:1 ellipse in a fresh process."""
    script = (
        "import re, core\n"
        "from bench.cost import SECTIONS\n"
        "def kib(name):\n"
        "    status = open('/proc/self/status').read()\n"
        "    return int(re.search(name + r':\\s+(\\d+) kB', status).group(1))\n"
        "open('/proc/self/clear_refs', 'w').write('5')  # the peak so far: now\n"
        "before = kib('VmRSS')\n"
        f"result = camberline.extract_camber(SECTIONS['ellipse 2:1'], method='{method}', "
        f"resolution={resolution})\n"
        "print(result.fields.distance.size, (kib('VmHWM') - before) * 1024)\n")
    root = Path(__file__).resolve().parents[1]
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True, cwd=root, env={**os.environ, "PYTHONPATH": str(root)})
    cells, grown = map(int, out.stdout.split())
    return cells, grown / cells


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-seconds", type=float, default=2.5,
                        help="stop each resolution series after a run this long (default 2.5)")
    parser.add_argument("--verbose", action="store_true", help="print every run")
    args = parser.parse_args(argv)
    if not 0 < args.max_seconds <= 30:
        parser.error("--max-seconds must be in (0, 30]")

    keep_heap()  # the workers' allocator settings
    timed("warm-up", SECTIONS["NACA 4412"], Method.FMM, None)
    measured = list(runs(args.max_seconds))
    if args.verbose:
        for run in measured:
            print(f"  {run.section:<18} {run.work.method:<5} {run.resolution:>5} "
                  f"{run.work.cells:>9} cells {run.work.points:>6} points "
                  f"{run.seconds:8.3f} s")
    fitted = [run for run in measured if run.seconds >= SHORTEST_S]
    x = np.array([features(run.work) for run in fitted])
    fit = CostModel(*map(float, expectile_fit(x, np.array([run.seconds for run in fitted]))))
    total = sum(run.seconds for run in measured)
    print(f"{len(measured)} runs ({total:.0f} s), {len(fitted)} of at least {SHORTEST_S} s "
          f"fitted as the {EXPECTILE} expectile:")
    terms = ", ".join(f"{term.name}={getattr(fit, term.name):.2g}" for term in fields(fit))
    print(f"  CostModel({terms})")
    print(describe("fitted here", ratios(fit, fitted)))
    committed = ratios(REFERENCE, fitted)
    print(describe("committed REFERENCE", committed))
    print(f"this machine is {np.median(committed):.2f} times the reference's time: "
          f"CAMBER_COST_SCALE={np.median(committed):.2f}")
    for method, resolution in (("fmm", 2048), ("heat", 512)):
        cells, per_cell = bytes_per_cell(method, resolution)
        print(f"memory: {method} on {cells:,} cells, {per_cell:.0f} bytes per cell at peak")


if __name__ == "__main__":
    main()
