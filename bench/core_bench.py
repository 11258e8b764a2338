"""Benchmark of the core pipeline over the UIUC sample, side by side with engeom (a script).

Prints, on the same files and interleaved file by file:

- the time per airfoil at default options (smooth reading) and engeom's (compiled Rust,
  inscribed circles; ``pip install -e '.[bench]'``), their median ratio, the share of files
  each answers, and both camber lines' accuracy on one metric: the medial error at the
  line's vertices and segment midpoints over 5-95 % chord against a dense arc-length spline
  through the file's points (the smooth section);
- the accuracy table by reading (smooth, polygon): share of checked points and of files
  within 1e-4 chord, median and p95 of each file's worst error, ends within 1 % chord;
- the median time of each stage;
- the time by number of points (cambered, symmetric and blunt sections at 200, 2,000 and
  20,000 points);
- whether the heat equation and fast marching agree on max camber to 1e-4 chord on every
  file.

engeom runs in a child process with a time limit per file: it panics or hangs on some files.
Without engeom installed the core is timed alone (said at once).

    python bench/core_bench.py [--files DIR] [--repeat 3] [--timeout 5] [--skip-engeom]
"""

from __future__ import annotations

import argparse
import importlib.util
import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import select  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline  # noqa: E402
from support.truth import SAMPLE, checked_points, medial_errors, spline_truth  # noqa: E402


@dataclass
class Answer:
    """One tool's answer on one file: time, camber line, edges; None fields if refused."""

    seconds: float = float("nan")
    camber: np.ndarray | None = None
    leading: np.ndarray | None = None
    trailing: np.ndarray | None = None
    refused: str = ""
    stages: dict[str, float] | None = None  # the fastest run's, ours only


KINDS = {
    "NACA 4412 (cambered)": lambda n: camberline.naca("4412", n),
    "NACA 0012 (symmetric)": lambda n: camberline.naca("0012", n),
    "NACA 23015 (reflex)": lambda n: camberline.naca("23015", n),
    "NACA 4412 blunt, open TE": lambda n: camberline.naca("4412", n, closed_te=False),
}
"""The sections of the point-count table, by number of points."""


def load(folder: Path) -> list[tuple[str, np.ndarray]]:
    return [(p.name, camberline.read_dat(camberline.decode_text(p.read_bytes())))
            for p in sorted(folder.glob("*.dat"))]


def ours(points: np.ndarray, repeat: int, **options) -> Answer:
    best, fastest = np.inf, None
    try:
        for _ in range(repeat):
            start = time.perf_counter()
            result = camberline.extract_camber(points, **options)
            if (seconds := time.perf_counter() - start) < best:
                best, fastest = seconds, result
    except camberline.CamberError as error:
        return Answer(refused=error.code)
    assert fastest is not None
    return Answer(best, fastest.camber, fastest.leading_edge, fastest.trailing_edge,
                  stages=dict(fastest.timings_ms))


def errors_of(answer: Answer, points: np.ndarray) -> np.ndarray:
    """Medial errors (chords) at an answer's vertices and segment midpoints, 5-95 % chord."""
    camber, leading, trailing = answer.camber, answer.leading, answer.trailing
    chord = float(np.hypot(*(trailing - leading)))
    along = (camber - leading) @ (trailing - leading) / chord**2
    return medial_errors(checked_points(camber, along), *spline_truth(points), chord)


def ends_of(answer: Answer, points: np.ndarray) -> float:
    """The farther of the two edges from the file's own (smallest-x point; midpoint of the
    first and last), in chords."""
    chord = float(np.hypot(*(answer.trailing - answer.leading)))
    leading = points[np.argmin(points[:, 0])]
    trailing = 0.5 * (points[0] + points[-1])
    return max(np.hypot(*(answer.leading - leading)),
               np.hypot(*(answer.trailing - trailing))) / chord


class Engeom:
    """engeom in a child process, one file at a time, restarted after a panic or a hang."""

    def __init__(self, timeout: float) -> None:
        self.timeout = timeout
        self.child: subprocess.Popen | None = None

    def _start(self) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, __file__, "--engeom-worker"],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, text=True)  # panics print traces

    def solve(self, points: np.ndarray) -> Answer:
        if self.child is None or self.child.poll() is not None:
            self.child = self._start()
        self.child.stdin.write(json.dumps(points.tolist()) + "\n")
        self.child.stdin.flush()
        ready, _, _ = select.select([self.child.stdout], [], [], self.timeout)
        line = self.child.stdout.readline() if ready else ""
        if not line:
            self.close()
            return Answer(refused="timeout" if not ready else "crashed")
        found = json.loads(line)
        if "error" in found:
            return Answer(refused=found["error"])
        return Answer(found["seconds"], np.array(found["camber"]), np.array(found["leading"]),
                      np.array(found["trailing"]))

    def close(self) -> None:
        if self.child is not None:
            self.child.kill()
            self.child.wait()
            self.child = None


def engeom_worker() -> None:
    """The child: points as a JSON line in, engeom's answer (or its error) as a line out."""
    from engeom.airfoil2 import AfGeometry, OrientFwdAft, OrientUpperLower
    from engeom.geom2 import Curve2

    for line in sys.stdin:
        points = np.array(json.loads(line), dtype=float)
        try:
            start = time.perf_counter()
            geometry = AfGeometry.from_geometric_analysis(
                Curve2(points), 1e-4, OrientFwdAft.tmax_fwd(), OrientUpperLower.curvature(),
                "auto", "auto")
            camber = np.asarray(geometry.camber.points)
            seconds = time.perf_counter() - start
            answer = {"seconds": seconds, "camber": camber.tolist(),
                      "leading": camber[0].tolist(), "trailing": camber[-1].tolist()}
        except BaseException as error:  # a Rust panic arrives as a BaseException
            answer = {"error": type(error).__name__}
        print(json.dumps(answer), flush=True)


def summary(name: str, answers: list[Answer], airfoils: list) -> str:
    answered = [(a, p) for a, (_, p) in zip(answers, airfoils, strict=True) if not a.refused]
    per_file = [errors_of(a, p) for a, p in answered]
    points = np.concatenate(per_file)
    worst = np.array([e.max() for e in per_file])
    ends = np.array([ends_of(a, p) for a, p in answered])
    return (f"{name:<16}{len(answered) / len(answers):>9.1%}{np.mean(points <= 1e-4):>11.2%}"
            f"{np.mean(worst <= 1e-4):>10.1%}{np.median(worst):>11.1e}"
            f"{np.percentile(worst, 95):>9.1e}{np.mean(ends <= 0.01):>10.1%}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=Path, default=SAMPLE)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=5.0)
    parser.add_argument("--skip-engeom", action="store_true")
    parser.add_argument("--engeom-worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.engeom_worker:
        engeom_worker()
        return
    airfoils = load(args.files)
    print(f"{len(airfoils)} airfoils from {args.files}")

    engeom = None
    if not args.skip_engeom:
        if importlib.util.find_spec("engeom") is None:
            print("engeom is not installed (pip install -e '.[bench]'): the core is timed "
                  "alone", flush=True)
        else:
            engeom = Engeom(args.timeout)
    smooth, theirs = [], []
    for _, points in airfoils:  # interleaved, file by file
        smooth.append(ours(points, args.repeat))
        if engeom is not None:
            theirs.append(min((engeom.solve(points) for _ in range(args.repeat)),
                              key=lambda a: a.seconds if not a.refused else np.inf))
    if engeom is not None:
        engeom.close()
    polygon = [ours(points, 1, outline="polygon") for _, points in airfoils]

    mine = np.array([a.seconds for a in smooth])
    print(f"\ncore (smooth, defaults): median {1e3 * np.nanmedian(mine):.2f} ms, p95 "
          f"{1e3 * np.nanpercentile(mine, 95):.2f} ms per airfoil")
    if theirs:
        other = np.array([a.seconds for a in theirs])
        both = np.isfinite(mine) & np.isfinite(other)
        refusals = sorted({a.refused for a in theirs if a.refused})
        print(f"engeom: median {1e3 * np.nanmedian(other):.2f} ms; answered "
              f"{np.mean(np.isfinite(other)):.1%} ({', '.join(refusals) or 'all'}); median "
              f"time ratio core / engeom {np.median(mine[both] / other[both]):.2f} on the "
              f"{both.sum()} files both answer (goal: 0.4)")
    stages = [a.stages for a in smooth if a.stages]
    print("stages, median ms: " + ", ".join(
        f"{stage} {np.median([s[stage] for s in stages]):.3f}" for stage in stages[0]))

    print("\naccuracy: medial error at vertices and segment midpoints, 5-95 % chord, against "
          "the file's spline")
    print(f"{'':<16}{'answered':>9}{'pts 1e-4':>11}{'files':>10}{'median':>11}{'p95':>9}"
          f"{'ends 1%':>10}")
    print(summary("core smooth", smooth, airfoils))
    print(summary("core polygon", polygon, airfoils))
    if theirs:
        print(summary("engeom", theirs, airfoils))

    print("\ntime by number of points (cosine spacing; goal at 20,000: 5x the 200-point time):")
    print(f"  {'section':<24}{'200':>9}{'2,000':>9}{'20,000':>9}{'ratio':>8}")
    for name, make in KINDS.items():
        times = [ours(make(count), args.repeat).seconds for count in (200, 2000, 20000)]
        print(f"  {name:<24}" + "".join(f"{1e3 * t:>7.2f}ms" for t in times)
              + f"{times[-1] / times[0]:>7.1f}x")
    print("  the same, shuffled (unordered clouds: bodies, then the hull through every point):")
    for name, make in KINDS.items():
        times = [ours(np.random.default_rng(0).permutation(make(count)), args.repeat).seconds
                 for count in (200, 2000, 20000)]
        print(f"  {name:<24}" + "".join(f"{1e3 * t:>7.2f}ms" for t in times)
              + f"{times[-1] / times[0]:>7.1f}x")

    print("\nheat against fast marching, max camber on every file:")
    gaps = []
    for _, points in airfoils:
        try:
            fmm = camberline.extract_camber(points, method="fmm").max_camber
            heat = camberline.extract_camber(points, method="heat").max_camber
            gaps.append(abs(fmm - heat))
        except camberline.CamberError:
            gaps.append(np.nan)
    gaps = np.array(gaps)
    print(f"  within 1e-4 chord: {np.mean(gaps <= 1e-4):.1%} of files (largest gap "
          f"{np.nanmax(gaps):.1e})")


if __name__ == "__main__":
    main()
