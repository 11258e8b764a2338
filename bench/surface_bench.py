"""Benchmark of camber surfaces: a 200,000-triangle wing at 50 stations (a script, not a test).

Builds the generated wing of ``support.wings`` fine enough for about 200,000 triangles, writes it
as binary and as ASCII STL in memory, and prints, best of ``--repeat`` runs in one process and
one thread, the time from the STL bytes to the camber surface, split into loading
(``core.read_mesh``), the 2D extraction of the stations (the sum of their own stage timings)
and the rest (cutting the mesh and assembling the surface), with the worst spanwise error
against the wing's exact values.

    python bench/surface_bench.py [--stations 50] [--repeat 3]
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
from support.wings import Wing  # noqa: E402


def run(data: bytes, stations: int) -> tuple[dict[str, float], core.CamberSurface]:
    """Seconds per phase for one run from STL bytes."""
    start = time.perf_counter()
    mesh = core.read_mesh(data, "stl")
    loaded = time.perf_counter()
    surface = core.camber_surface(mesh, stations=stations, span_axis=(0.0, 0.0, 1.0))
    done = time.perf_counter()
    extract = 1e-3 * sum(sum(section.timings_ms.values())
                         for section in surface.sections if section is not None)
    return {"load": loaded - start, "cut": done - loaded - extract, "extract": extract,
            "total": done - start}, surface


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stations", type=int, default=50)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    # 100 generating sections: the stations fall between them.
    wing = Wing(n_chord=500, n_sections=100)
    mesh = wing.mesh()
    files = {"binary STL": mesh.export(file_type="stl"),
             "ASCII STL": mesh.export(file_type="stl_ascii").encode()}
    print(f"wing: {len(mesh.faces)} triangles, {len(mesh.vertices)} vertices; "
          f"{args.stations} stations; best of {args.repeat}, one process, one thread")
    print(f"{'file':<12}{'MB':>7}{'load s':>9}{'cut s':>8}{'2D s':>8}{'total s':>9}"
          f"{'2D ms/station':>15}")
    for name, data in files.items():
        runs = [run(data, args.stations) for _ in range(args.repeat)]
        best = min(runs, key=lambda found: found[0]["total"])
        times, surface = best
        print(f"{name:<12}{len(data) / 1e6:>7.1f}{times['load']:>9.3f}{times['cut']:>8.3f}"
              f"{times['extract']:>8.3f}{times['total']:>9.3f}"
              f"{1e3 * times['extract'] / args.stations:>15.1f}")
    z = surface.stations
    failed = sum(error is not None for error in surface.errors)
    chord = np.max(np.abs(surface.chord / wing.chord(z) - 1))
    twist = np.max(np.abs(surface.twist_deg - wing.chord_angle_deg(z)))
    camber = np.max(np.abs(surface.max_camber - wing.max_camber(z)))
    print(f"worst error over the stations ({failed} failed): chord {chord:.1e} relative, "
          f"twist {twist:.1e} deg, max camber {camber:.1e} chord")

if __name__ == "__main__":
    main()
