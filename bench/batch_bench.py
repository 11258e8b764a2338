"""``camber batch`` against the compute limit (a script, not a test).

For the UIUC sample and for a folder of ``--many`` files (the sample's files copied under new
names), runs ``camber batch FOLDER --out OUT`` as a new process, ``--runs`` times, and prints
its files per second from the command's launch to its exit (Python's start, its imports and
its workers' included), against the limit measured in this process just before: the cores
(``--workers``) over the median time of reading and extracting one of the folder's files here.

    python bench/batch_bench.py [--runs 3] [--many 2000] [--workers 2]
"""

from __future__ import annotations

import argparse
import contextlib
import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import shutil  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline  # noqa: E402
from support.truth import SAMPLE  # noqa: E402

CAMBER = str(Path(sys.executable).with_name("camber"))


def compute_s(paths: list[Path]) -> float:
    """Median seconds of reading and extracting one file, in this process (best of three)."""
    times = []
    for path in paths:
        best = float("inf")
        for _ in range(3):
            started = time.perf_counter()
            with contextlib.suppress(camberline.CamberError):
                camberline.extract_camber(camberline.read_dat(
                    camberline.decode_text(path.read_bytes())))
            best = min(best, time.perf_counter() - started)
        times.append(best)
    return statistics.median(times)


def batch_s(folder: Path, workers: int) -> float:
    """Seconds of one ``camber batch`` of ``folder``, from its launch to its exit."""
    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        subprocess.run([CAMBER, "batch", str(folder), "--out", str(Path(out) / "out.jsonl"),
                        "--workers", str(workers)], check=True, capture_output=True)
        return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--many", type=int, default=2000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    sample = sorted(SAMPLE.glob("*.dat"))
    with tempfile.TemporaryDirectory() as many:
        for index in range(args.many):
            source = sample[index % len(sample)]
            shutil.copyfile(source, Path(many) / f"{index:05d}-{source.name}")
        print(f"{'folder':<22}{'files':>7}{'limit/s':>9}{'files/s':>9}{'of limit':>10}  runs")
        for name, folder in (("UIUC sample", SAMPLE), (f"{args.many} copies", Path(many))):
            paths = sorted(folder.glob("*.dat"))
            limit = args.workers / compute_s(paths[:: max(1, len(paths) // 250)])
            rates = [len(paths) / batch_s(folder, args.workers) for _ in range(args.runs)]
            rate = statistics.median(rates)
            print(f"{name:<22}{len(paths):>7}{limit:>9.0f}{rate:>9.0f}{rate / limit:>10.0%}  "
                  + ", ".join(f"{r:.0f}" for r in rates))
    print("goal: 75 % of the limit or more, the command's start included")


if __name__ == "__main__":
    main()
