"""``camber FILE --blade [--axial AX,AY] [--pitch P]``, and the same options of a batch."""

from __future__ import annotations

import json
import re
from pathlib import Path

import orjson
import pytest

import camberline
from camberline.service.api.schemas import CamberOptions, CamberResponse
from camberline.service.cli import main
from camberline.service.cli.fanout import sent_options
from camberline.service.compute.task import NO_LIMITS, Blade, Options, Section, compute
from support.sections import PRITCHARD_SAMPLE, blade_dat

from ..helpers import result_lines

TEXT, TRUTH = blade_dat()
PITCH = PRITCHARD_SAMPLE.pitch


@pytest.fixture
def blade_file(tmp_path: Path) -> Path:
    path = tmp_path / "pritchard.dat"
    path.write_text(TEXT)
    return path


def blade_rows(out: str) -> dict[str, list[float]]:
    """The numbers of each row of the blade table (the lines after its title)."""
    _, blade = out.split("\nblade: ")
    rows = re.findall(r"^  (\S+(?: \S+)*?)  +(.+)$", blade, flags=re.MULTILINE)
    return {label: [float(n) for n in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", value)]
            for label, value in rows}


def test_blade_table(blade_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(blade_file), "--blade", "--axial=-1,0", "--pitch", str(PITCH)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("pritchard.dat: fmm, medial")  # the section's table first
    assert "\nblade: angles counter-clockwise from axial (-1, 0), lengths in input units\n" in out
    result = camberline.extract_camber(camberline.read_dat(TEXT))
    expected = camberline.blade_parameters(result, axial=(-1, 0), pitch=PITCH)
    rows = blade_rows(out)
    for label, value in [("inlet angle", expected.inlet_angle_deg),
                         ("outlet angle", expected.outlet_angle_deg),
                         ("camber angle", expected.camber_angle_deg),
                         ("stagger", expected.stagger_deg),
                         ("LE wedge", expected.le_wedge_deg),
                         ("TE wedge", expected.te_wedge_deg)]:
        assert rows[label] == [round(value, 2)], label
    # From axial (-1, 0): Pritchard's 35 and -57 degrees (from +x) less 180.
    assert rows["inlet angle"][0] == pytest.approx(TRUTH.inlet_angle_deg - 180, abs=0.5)
    assert rows["outlet angle"][0] == pytest.approx(TRUTH.outlet_angle_deg + 180, abs=0.5)
    assert rows["LE circle"][:3] == pytest.approx(
        [expected.le_circle.radius, *expected.le_circle.centre], rel=1e-5)
    assert rows["TE circle"][0] == pytest.approx(TRUTH.te_radius, rel=0.03)
    assert rows["area"] == pytest.approx([expected.area], rel=1e-5)
    assert rows["Ixx Iyy Ixy"] == pytest.approx([expected.ixx, expected.iyy, expected.ixy],
                                                rel=1e-5)
    assert rows["throat"] == pytest.approx([expected.throat, *expected.throat_points.ravel()],
                                           rel=1e-5, abs=1e-6)
    assert rows["throat"][0] == pytest.approx(TRUTH.throat, rel=5e-3)
    assert rows["solidity"] == [round(expected.solidity, 4)]


def test_without_pitch_no_throat_and_a_sharp_edge_says_so(
        capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    naca = tmp_path / "naca4412.dat"
    naca.write_text("NACA 4412\n" + "".join(f"{x} {y}\n" for x, y in camberline.naca("4412", 301)))
    assert main([str(naca), "--blade"]) == 0
    out = capsys.readouterr().out
    assert "from axial (1, 0)" in out
    assert re.search(r"^  TE circle +none \(sharp or square\)$", out, flags=re.MULTILINE)
    assert "throat" not in out and "solidity" not in out


def test_no_blade_unless_asked(blade_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(blade_file)]) == 0
    assert "blade" not in capsys.readouterr().out.replace("pritchard", "")
    assert main([str(blade_file), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["blade"] is None


def test_json_carries_the_blade_object(blade_file: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(blade_file), "--json", "--pitch", str(PITCH)]) == 0  # --pitch: a blade
    answer = json.loads(capsys.readouterr().out)
    CamberResponse.model_validate(answer)
    served = compute(Section(dat=TEXT, options=Options(blade=Blade(pitch=PITCH))), NO_LIMITS)
    assert answer["blade"] == served["blade"]
    assert answer["blade"]["throat"] == pytest.approx(TRUTH.throat, rel=5e-3)


def test_bad_blade_options(blade_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(blade_file), "--axial", "0,0"]) == 1
    assert "invalid_option: axial must be a finite, non-zero direction" in capsys.readouterr().err
    assert main([str(blade_file), "--pitch", "0.05"]) == 1
    assert "invalid_option: pitch is too small" in capsys.readouterr().err
    for bad in (["--axial", "1"], ["--axial", "a,b"], ["--pitch", "x"]):
        with pytest.raises(SystemExit) as caught:
            main([str(blade_file), *bad])
        assert caught.value.code == 2
    assert "is not two numbers AX,AY" in capsys.readouterr().err


def test_a_batch_takes_the_blade_options(blade_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "results.jsonl"
    assert main(["batch", str(blade_file.parent), "--out", str(out), "--workers", "1",
                 "--pitch", str(PITCH)]) == 0
    (line,) = result_lines(out).values()
    assert line["result"]["blade"]["throat"] == pytest.approx(TRUTH.throat, rel=5e-3)
    # Through a service: the option is sent as the contract has it.
    sent = orjson.dumps(sent_options(Options(blade=Blade(axial=(0.0, 1.0), pitch=PITCH))),
                        default=sorted)
    assert CamberOptions.model_validate_json(sent).to_options().blade == Blade(
        axial=(0.0, 1.0), pitch=PITCH)
