"""``camber FILE`` on a multi-element file, and the command's smaller sharpenings: round-off
printed as 0, a folder pointed to ``camber batch``, an unreachable service leaving no output,
``camber surface --blade`` tabling the blades."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import camberline
from camberline.service.api.schemas import ElementsResponse
from camberline.service.cli import main
from camberline.service.cli.command import PICTURE, picture
from camberline.service.compute.task import NO_LIMITS, Elements, Options, extract_elements
from support.configurations import SLAT_MAIN_FLAP, as_dat, slat_main_flap
from support.server import free_port
from support.wings import RotorBlade

from ..helpers import camber

NAMES = [element.name for element in SLAT_MAIN_FLAP]


@pytest.fixture
def config_file(tmp_path: Path) -> Path:
    path = tmp_path / "high-lift.dat"
    path.write_text(as_dat(slat_main_flap(160), NAMES))
    return path


def test_a_multi_element_file_tables_each_element_and_the_configuration(
        config_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(config_file)]) == 0
    out = capsys.readouterr().out
    titles = re.findall(r"^high-lift\.dat (\w+): fmm, medial", out, flags=re.MULTILINE)
    assert titles == NAMES
    found = camberline.extract_elements(config_file.read_text())
    chords = [float(c) for c in re.findall(r"^  max camber +(-?\d+\.\d+)", out, re.MULTILINE)]
    assert chords == [round(e.max_camber, 4) for e in found.elements]
    assert "high-lift.dat: 3 elements, main element 2" in out
    rows = re.findall(r"^  element (\d) (?:\((.+?)\))? +chord (\S+), angle (\S+) deg", out,
                      flags=re.MULTILINE)
    assert [(int(k), names) for k, names, _, _ in rows] == [(1, "slat"), (2, "main, main"),
                                                            (3, "flap")]
    assert [float(angle) for *_, angle in rows] == pytest.approx([30.0, 0.0, -30.0], abs=0.01)
    gaps = re.findall(r"^  gap (\d-\d) +(\S+) from .+; overlap (\S+)$", out, flags=re.MULTILINE)
    assert [(pair, float(gap), float(overlap)) for pair, gap, overlap in gaps] == [
        ("1-2", round(found.gap[0], 4), round(found.overlap[0], 4)),
        ("2-3", round(found.gap[1], 4), round(found.overlap[1], 4))]


def test_a_multi_element_file_as_json_and_png(config_file: Path, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "high-lift.png"
    assert main([str(config_file), "--json", "--png", str(png)]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert ElementsResponse.model_validate(answer).model_dump(mode="json") == answer
    expected = extract_elements(Elements(dat=config_file.read_text()), NO_LIMITS).result
    assert answer["gap"] == pytest.approx(expected.gap.tolist(), abs=1e-12)
    assert answer["names"] == NAMES
    # Each element's picture (distance field over ridge), front to back, 8 px apart.
    with_images = extract_elements(Elements(dat=config_file.read_text(), options=Options(
        images=frozenset(PICTURE))), NO_LIMITS)
    heights = [Image.open(io.BytesIO(picture(e.images))).height for e in with_images.elements]
    assert Image.open(png).height == sum(heights) + 8 * 2


def test_round_off_prints_as_zero(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A symmetric section's max camber of 1e-18 is 0.0000, never -0.0000; a blade's centre
    at -6.95e-10 is 0."""
    path = tmp_path / "plate.dat"
    h = 0.025
    x = np.linspace(0.0, 1.0, 40)
    plate = np.concatenate([np.column_stack([x, np.full(40, -h)]),
                            np.column_stack([x[::-1], np.full(40, h)])])
    path.write_text("plate\n" + "".join(f"{a:.6f} {b:.6f}\n" for a, b in plate))
    assert main([str(path), "--blade"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^  max camber     0\.0000 at", out, flags=re.MULTILINE), out
    assert "-0.0000" not in out and "e-1" not in out and "e-2" not in out


def test_a_folder_is_pointed_to_camber_batch(tmp_path: Path) -> None:
    run = camber(tmp_path)
    assert run.returncode == 2
    assert f"{tmp_path} is a folder: `camber batch {tmp_path} --out results.jsonl`" in run.stderr


def test_an_unreachable_service_leaves_no_output(tmp_path: Path) -> None:
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "a.dat").write_text("naca\n" + "".join(
        f"{x} {y}\n" for x, y in camberline.naca("0012", 40)))
    out = tmp_path / "results.jsonl"
    url = f"http://127.0.0.1:{free_port()}"
    run = camber("batch", folder, "--out", out, "--url", url, "--retries", "0")
    assert run.returncode == 1
    assert f"cannot reach {url}" in run.stderr and "Error(" not in run.stderr
    assert not out.exists()


def test_surface_blade_tables_the_blades(tmp_path: Path) -> None:
    blade = RotorBlade()
    path = tmp_path / "blade.ply"
    blade.mesh().export(path)
    radii = (blade.section_r[1:] + blade.section_r[:-1]) / 2
    spanwise = tmp_path / "blade.json"
    run = camber("surface", path, "--cut", "cylinder", "--axis", "0,0,2", "--axis-point",
                 "0,0,-1", "--stations", ",".join(map(str, radii)), "--blade", "--pitch",
                 "0.4", "--json", spanwise, "--workers", "1")
    assert run.returncode == 0, run.stderr
    answer = json.loads(spanwise.read_text())
    _, table = run.stdout.split("\nblades: ")
    rows = [line.split() for line in table.splitlines()[2:2 + len(radii)]]
    assert [float(row[0]) for row in rows] == pytest.approx(radii, abs=1e-3)
    for row, found in zip(rows, answer["blades"], strict=True):
        assert float(row[1]) == pytest.approx(found["inlet_angle_deg"], abs=0.006)
        assert float(row[2]) == pytest.approx(found["outlet_angle_deg"], abs=0.006)
        assert float(row[7]) == pytest.approx(found["throat"], rel=1e-3)
        assert float(row[8]) == pytest.approx(found["solidity"], abs=1e-4)
