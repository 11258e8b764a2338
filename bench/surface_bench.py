"""Benchmark of camber surfaces: a 200,000-triangle wing at 50 stations (a script, not a test).

Builds the generated wing of ``support.wings`` fine enough for about 200,000 triangles, writes it
as binary and as ASCII STL in memory, and prints, best of ``--repeat`` runs in one process and
one thread, the time from the STL bytes to the camber surface, split into loading
(``camberline.read_mesh``), the 2D extraction of the stations (the sum of their own stage timings)
and the rest (cutting the mesh and assembling the surface), with the worst spanwise error
against the wing's exact values.

Then the same binary STL through the service's path: on a compute pool of ``--workers``
processes (started once, beforehand), the bytes to the JSON answer of
``POST /v1/camber/surface`` (one worker reads and cuts, the stations spread over all of them,
one assembles), best of ``--repeat``; and ``camber surface`` on the file, the command's whole
run (Python's start, its imports and the pool's included).

    python bench/surface_bench.py [--stations 50] [--repeat 3] [--workers 2]
"""

from __future__ import annotations

import argparse
import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import asyncio  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import orjson  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import camberline  # noqa: E402
from camberline.service.compute import ComputePool, worker  # noqa: E402
from camberline.service.compute.surface import (  # noqa: E402
    NO_SURFACE_LIMITS,
    Surface,
    SurfaceOptions,
    compute_surface,
)
from support.wings import Wing  # noqa: E402

Z_AXIS = (0.0, 0.0, 1.0)


def run(data: bytes, stations: int) -> tuple[dict[str, float], camberline.CamberSurface]:
    """Seconds per phase for one run from STL bytes."""
    start = time.perf_counter()
    mesh = camberline.read_mesh(data, "stl")
    loaded = time.perf_counter()
    surface = camberline.camber_surface(mesh, stations=stations, span_axis=Z_AXIS)
    done = time.perf_counter()
    extract = 1e-3 * sum(sum(section.timings_ms.values())
                         for section in surface.sections if section is not None)
    return {"load": loaded - start, "cut": done - loaded - extract, "extract": extract,
            "total": done - start}, surface


async def on_the_pool(data: bytes, stations: int, workers: int, repeat: int
                      ) -> tuple[float, dict[str, float]]:
    """Best seconds from STL bytes to the JSON answer on a started pool, and that run's
    phases (ms) as the answer reports them."""
    surface = Surface(mesh=data, file_type="stl",
                      options=SurfaceOptions(stations=stations, span_axis=Z_AXIS))
    runs = []
    async with ComputePool(workers, initializer=worker.initialize,
                           preload=worker.PRELOAD) as pool:
        for _ in range(repeat + 1):  # the first warms the workers up
            async with pool.reserve(pool.size) as lanes:
                start = time.perf_counter()
                answer = orjson.loads(await compute_surface(pool, surface, NO_SURFACE_LIMITS,
                                                            lanes))
                runs.append((time.perf_counter() - start, answer["timings_ms"]))
    return min(runs[1:], key=lambda run: run[0])


def by_the_command(data: bytes, stations: int, workers: int) -> float:
    """Seconds of ``camber surface`` on the file, writing the mesh and the answer."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "wing.stl"
        path.write_bytes(data)
        start = time.perf_counter()
        subprocess.run([str(Path(sys.executable).with_name("camber")), "surface", str(path),
                        "--stations", str(stations), "--axis", "0,0,1", "--workers",
                        str(workers), "--out", str(Path(folder) / "surface.obj"), "--json",
                        str(Path(folder) / "spanwise.json")], check=True,
                       capture_output=True)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--stations", type=int, default=50)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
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

    seconds, phases = asyncio.run(on_the_pool(files["binary STL"], args.stations, args.workers,
                                              args.repeat))
    print(f"binary STL on a pool of {args.workers} workers, bytes to the JSON answer: "
          f"{seconds:.3f} s (" + ", ".join(f"{name} {ms / 1e3:.3f}" for name, ms in
                                          phases.items()) + " s)")
    print(f"camber surface on the file, the whole command: "
          f"{by_the_command(files['binary STL'], args.stations, args.workers):.2f} s")


if __name__ == "__main__":
    main()
