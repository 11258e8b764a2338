"""``camber surface``: a mesh or sections file to the camber surface's mesh and the service's
answer, on the compute pool, as the installed script runs it."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import trimesh

import camberline
from camberline.service.api.surface_schemas import SurfaceResponse
from support.wings import RotorBlade, Wing

from ..helpers import camber

WING = Wing()
BLADE = RotorBlade()


@pytest.fixture(scope="module")
def wing_stl(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("surface") / "wing.stl"
    WING.mesh().export(path)
    return path


def test_a_mesh_to_an_obj_and_the_answer(wing_stl: Path, tmp_path: Path) -> None:
    out, spanwise = tmp_path / "surface.obj", tmp_path / "spanwise.json"
    run = camber("surface", wing_stl, "--stations", "12", "--axis", "0,0,1", "--out", out,
                 "--json", spanwise, "--workers", "2")
    assert run.returncode == 0, run.stderr
    mesh = camberline.read_mesh(wing_stl.read_bytes(), "stl")
    expected = camberline.camber_surface(mesh, stations=12, span_axis=(0.0, 0.0, 1.0))
    mesh = trimesh.load_mesh(out)
    assert len(mesh.faces) == len(expected.to_mesh().faces) == 11 * 100 * 2
    assert mesh.area == pytest.approx(expected.to_mesh().area, rel=1e-6)
    answer = json.loads(spanwise.read_text())
    assert SurfaceResponse.model_validate(answer).model_dump(mode="json") == answer
    assert answer["mesh"] is None  # it is in surface.obj
    assert answer["chord"] == pytest.approx(expected.chord.tolist(), abs=1e-12)
    assert answer["twist_deg"] == pytest.approx(expected.twist_deg.tolist(), abs=1e-12)
    # The table: one line a station, the progress bar on stderr.
    rows = re.findall(r"^ +(\d+\.\d+) +(\d+\.\d+) +(-?\d+\.\d+)", run.stdout, flags=re.MULTILINE)
    assert [float(span) for span, _, _ in rows] == pytest.approx(expected.stations, abs=1e-3)
    assert [float(chord) for _, chord, _ in rows] == pytest.approx(expected.chord, rel=1e-3)
    assert run.stdout.startswith("wing.stl: 12 stations (12 with a camber line), plane cuts")
    assert "12/12" in run.stderr and "station" in run.stderr
    assert f"wrote {out} (2200 triangles), {spanwise}" in run.stdout


def test_a_rotor_blade_on_cylinders(tmp_path: Path) -> None:
    path, out = tmp_path / "blade.ply", tmp_path / "blade.glb"
    BLADE.mesh().export(path)
    radii = (BLADE.section_r[1:] + BLADE.section_r[:-1]) / 2
    spanwise = tmp_path / "blade.json"
    run = camber("surface", path, "--cut", "cylinder", "--axis", "0,0,2", "--axis-point",
                 "0,0,-1", "--stations", ",".join(map(str, radii)), "--blade", "--out", out,
                 "--json", spanwise, "--workers", "1")
    assert run.returncode == 0, run.stderr
    answer = json.loads(spanwise.read_text())
    assert answer["stations"] == pytest.approx(radii, abs=1e-12)
    outlet = [blade["outlet_angle_deg"] for blade in answer["blades"]]
    assert outlet == pytest.approx(BLADE.outlet_deg(radii), abs=1.0)
    assert len(trimesh.load_mesh(out).faces) == (len(radii) - 1) * 100 * 2


def test_sections_from_json_and_refusals(tmp_path: Path) -> None:
    sections = tmp_path / "wing.json"
    sections.write_text(json.dumps({"sections": [s.tolist() for s in WING.sections()[::5]]}))
    run = camber("surface", sections, "--method", "heat", "--workers", "1")
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("wing.json: 6 stations (6 with a camber line)")
    span = [float(line.split()[0]) for line in run.stdout.splitlines()[2:8]]
    assert span == pytest.approx(np.linspace(0.0, 5.0, 6), abs=1e-9)

    refused = camber("surface", sections, "--stations", "4", "--workers", "1")
    assert refused.returncode == 1
    assert "invalid_option: stations are the given sections" in refused.stderr
    garbage = tmp_path / "part.stl"
    garbage.write_bytes(b"not a mesh at all")
    refused = camber("surface", garbage, "--workers", "1")
    assert (refused.returncode, refused.stdout) == (1, "")
    assert "part.stl: not_a_mesh" in refused.stderr
    assert camber("surface", sections, "--out", tmp_path / "x.step").returncode == 2
