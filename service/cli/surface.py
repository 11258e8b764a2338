"""``camber surface``: the camber surface of a wing or blade (a mesh file, or sections as JSON)
on the compute pool, its stations in parallel, with a progress bar on stderr.

The answer is that of ``POST /v1/camber/surface``, computed by the same tasks: ``--json``
writes it (its mesh aside, in ``--out``), and a table of it goes to stdout.
"""

from __future__ import annotations

import asyncio
import base64
import dataclasses
import sys
import time
from pathlib import Path
from typing import Any

import orjson
from tqdm import tqdm

import camberline

from ..compute import ComputePool, worker
from ..compute.surface import NO_SURFACE_LIMITS, Surface, SurfaceOptions, compute_surface
from ..problems import FAILURES, problem
from .text import shown

__all__ = ["parse_stations", "parse_vector", "read_surface", "run", "table"]


def parse_vector(text: str) -> tuple[float, ...]:
    """Numbers separated by commas, as ``--axis 0,0,1`` gives them.

    Examples
    --------
    >>> parse_vector("0, 0,1")
    (0.0, 0.0, 1.0)
    """
    return tuple(float(part) for part in text.split(","))


def parse_stations(text: str) -> int | tuple[float, ...]:
    """A count (``20``) or span positions (``0.5,1,2.5``; ``2.0`` is one position).

    Examples
    --------
    >>> parse_stations("20"), parse_stations("0.5,1"), parse_stations("2.0")
    (20, (0.5, 1.0), (2.0,))
    """
    return int(text) if text.strip().isdigit() else parse_vector(text)


def read_surface(path: Path, options: SurfaceOptions) -> Surface:
    """The surface in ``path``: a mesh file by its suffix, or sections in a ``.json`` file
    (the body of ``POST /v1/camber/surface``, or just its list of sections).

    Raises
    ------
    OSError
        The file cannot be read.
    ValueError
        A ``.json`` file that holds no list of sections.
    """
    data = path.read_bytes()
    if path.suffix.lower() != ".json":
        return Surface(mesh=data, file_type=path.suffix, options=options)
    parsed = orjson.loads(data)
    sections = parsed.get("sections") if isinstance(parsed, dict) else parsed
    if not isinstance(sections, list):
        raise ValueError("a sections file holds {\"sections\": [...]} or the list itself")
    return Surface(sections=sections, options=options)


async def _compute(surface: Surface, workers: int, bar: tqdm) -> bytes:
    async with ComputePool(workers, initializer=worker.initialize,
                           preload=worker.PRELOAD) as pool, pool.reserve(pool.size) as lanes:
        bar.set_description("stations")
        return await compute_surface(pool, surface, NO_SURFACE_LIMITS, lanes, bar.update)


def run(path: Path, options: SurfaceOptions, *, workers: int, out: Path | None,
        json_out: Path | None) -> int:
    """Compute the surface in ``path``, write ``out`` (the mesh) and ``json_out`` (the
    answer), print the table; returns the exit status."""
    if out is not None:
        options = dataclasses.replace(options, export=camberline.MeshFormat(out.suffix.lower()[1:]))
    try:
        surface = read_surface(path, options)
    except (OSError, ValueError) as error:
        print(f"camber: cannot read {path}: {error}", file=sys.stderr)
        return 1
    started = time.perf_counter()
    with tqdm(total=surface.station_count, unit="station", file=sys.stderr,
              desc="starting") as bar:
        try:
            answer = orjson.loads(asyncio.run(_compute(surface, workers, bar)))
        except FAILURES as error:
            bar.close()
            document = problem(error)
            print(f"camber: {path}: {document['code']}: {document['detail']}", file=sys.stderr)
            return 1
    elapsed = time.perf_counter() - started
    mesh = answer["mesh"]
    answer["mesh"] = None  # in its own file
    if out is not None:
        out.write_bytes(base64.b64decode(mesh["data"]))
    if json_out is not None:
        json_out.write_bytes(orjson.dumps(answer, option=orjson.OPT_INDENT_2))
    print(table(path.name, answer))
    written = [f"{out} ({mesh['faces']} triangles)"] if out is not None else []
    written += [str(json_out)] if json_out is not None else []
    print(f"{len(answer['stations'])} stations in {elapsed:.2f} s on {workers} workers"
          + (f"; wrote {', '.join(written)}" if written else ""))
    return 0


def table(name: str, answer: dict[str, Any]) -> str:
    """The spanwise parameters of a surface answer as aligned text lines, one a station.

    Examples
    --------
    >>> sections = [[[x * c, y * c, z] for x, y in camberline.naca("2412", 60).tolist()]
    ...             for z, c in ((0.0, 1.0), (1.0, 0.5))]
    >>> from camberline.service.answer import SurfaceExtraction, surface_answer
    >>> answer = surface_answer(SurfaceExtraction(camberline.camber_surface(sections), {}))
    >>> lines = table("wing", answer).splitlines()
    >>> print(lines[0])
    wing: 2 stations (2 with a camber line), plane cuts along (0, 0, 1)
    >>> lines[3].split()[:2], lines[3].split()[3:]
    (['1', '0.5'], ['0.0200', '0.405', '0.1200', '0.300'])
    """
    axis = ", ".join(f"{value:.4g}" for value in answer["span_axis"])
    ok = sum(error is None for error in answer["errors"])
    lines = [f"{name}: {len(answer['stations'])} stations ({ok} with a camber line), "
             f"{answer['cut']} cuts along ({axis})",
             f"{'span':>10}{'chord':>10}{'twist (deg)':>14}{'max camber':>12}{'at':>7}"
             f"{'max thickness':>15}{'at':>7}"]
    for k, station in enumerate(answer["stations"]):
        error = answer["errors"][k]
        if error is not None:
            lines.append(f"{station:>10.4g}  {error['code']}: {error['detail']}")
            continue
        lines.append(f"{station:>10.4g}{answer['chord'][k]:>10.4g}"
                     f"{answer['twist_deg'][k]:>14.2f}{answer['max_camber'][k]:>12.4f}"
                     f"{answer['max_camber_at'][k]:>7.3f}{answer['max_thickness'][k]:>15.4f}"
                     f"{answer['max_thickness_at'][k]:>7.3f}")
    if answer["blades"] is not None:
        lines += ["", *_blade_lines(answer)]
    return "\n".join(lines)


def _blade_lines(answer: dict[str, Any]) -> list[str]:
    """The blade parameters of each station (the ``blade`` option): its metal angles,
    stagger, edge radii and, with a pitch, the throat and the solidity."""
    lines = ["blades: angles counter-clockwise from axial in each station's frame (degrees), "
             "lengths in input units",
             f"{'span':>10}{'inlet':>9}{'outlet':>9}{'camber':>9}{'stagger':>9}"
             f"{'LE radius':>11}{'TE radius':>11}{'throat':>10}{'solidity':>10}"]

    def radius(circle: dict[str, Any] | None) -> str:
        return f"{'-' if circle is None else format(circle['radius'], '.4g'):>11}"

    def optional(value: float | None, spec: str, width: int) -> str:
        return f"{'-' if value is None else format(value, spec):>{width}}"

    for k, station in enumerate(answer["stations"]):
        blade = answer["blades"][k]
        if blade is None:
            lines.append(f"{station:>10.4g}  none: {answer['errors'][k]['code']}")
            continue
        lines.append(f"{station:>10.4g}{shown(blade['inlet_angle_deg'], '.2f'):>9}"
                     f"{shown(blade['outlet_angle_deg'], '.2f'):>9}"
                     f"{shown(blade['camber_angle_deg'], '.2f'):>9}"
                     f"{shown(blade['stagger_deg'], '.2f'):>9}"
                     f"{radius(blade['le_circle'])}{radius(blade['te_circle'])}"
                     f"{optional(blade['throat'], '.4g', 10)}"
                     f"{optional(blade['solidity'], '.4f', 10)}")
    return lines

