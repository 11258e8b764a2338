"""``camber compare NOMINAL MEASURED``: the table, the service's answer, the picture; and a
scan's noise in ``camber FILE``'s table."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import camberline
from camberline.service.api.compare_schemas import CompareResponse
from camberline.service.cli import main
from support.scans import changed_naca, clean_section, scanned


def write(path: Path, points: np.ndarray) -> Path:
    path.write_text(path.stem + "\n" + "".join(f"{x:.8f} {y:.8f}\n" for x, y in points))
    return path


@pytest.fixture
def sections(tmp_path: Path) -> tuple[Path, Path]:
    return (write(tmp_path / "nominal.dat", camberline.naca("4412", 200)),
            write(tmp_path / "scan.dat", changed_naca("4412", 2000)))


def test_table(sections, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", *map(str, sections)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("scan.dat against nominal.dat: measured minus nominal")

    def row(label: str) -> list[float]:
        (found,) = re.findall(rf"^  {label} +(.+)$", out, flags=re.MULTILINE)
        return [float(number) for number in re.findall(r"[-+]?\d+\.\d+(?:e[-+]\d+)?", found)]

    assert row("twist") == [pytest.approx(0.3, abs=0.02)]
    assert row("max camber delta") == [pytest.approx(0.002, abs=2e-4)]
    assert row("measured noise")[0] == pytest.approx(5e-5, rel=0.5)
    assert "warning" in out and "noisy_outline" in out


def test_json_is_the_services_answer(sections, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", *map(str, sections), "--json", "--stations", "21"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert CompareResponse.model_validate(answer).model_dump(mode="json") == answer
    assert len(answer["chord_fraction"]) == 21


def test_png(sections, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "compare.png"
    assert main(["compare", *map(str, sections), "--png", str(out)]) == 0
    image = Image.open(out)
    assert image.size[0] == 900 and image.size[1] > 500
    # Both outlines drawn: grey pixels (nominal) and black (measured).
    pixels = np.asarray(image.convert("RGB")).reshape(-1, 3)
    assert (pixels == [170, 170, 170]).all(axis=1).any()
    assert (pixels == [0, 0, 0]).all(axis=1).any()
    assert capsys.readouterr().out.startswith("scan.dat against nominal.dat")


def test_an_unreadable_section_fails(tmp_path: Path, sections,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.dat"
    bad.write_text("not an airfoil\n")
    assert main(["compare", str(sections[0]), str(bad)]) == 1
    assert "the measured section" in capsys.readouterr().err


def test_a_scans_noise_is_in_the_table(tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path / "scan.dat", scanned(clean_section("sharp", 2000), 1e-4, "ordered"))
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    assert ", fit outline," in out.splitlines()[0]
    (noise,) = re.findall(r"^  noise +(\S+)", out, flags=re.MULTILINE)
    assert float(noise) == pytest.approx(1e-4, rel=0.5)
    assert "noisy_outline" in out
