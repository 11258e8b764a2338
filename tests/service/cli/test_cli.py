"""The ``camber`` command: one file in-process, batches as the installed script."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

import camberline
from camberline import RIDGE_LEGEND
from camberline.service.api.schemas import CamberResponse
from camberline.service.cli import main
from camberline.service.compute.task import NO_LIMITS, Options, Section, compute
from support.truth import DATA

from ..helpers import CAMBER, camber, result_lines

E694 = DATA / "e694.dat"
JOB = Path(__file__).resolve().parents[3] / "docker" / "k8s" / "batch-job.yaml"


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """The test data files and one that is not an airfoil."""
    folder = tmp_path / "in"
    folder.mkdir()
    for path in DATA.glob("*.dat"):
        shutil.copy(path, folder)
    (folder / "zz-bad.dat").write_text("not an airfoil\n")
    (folder / "README.md").write_text("not a .dat file\n")
    return folder


def test_table_shows_the_cores_parameters(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(E694)]) == 0
    out = capsys.readouterr().out
    result = camberline.extract_camber(camberline.read_dat(E694.read_text()))

    def row(label: str) -> list[float]:
        (found,) = re.findall(rf"^  {label} +(.+)$", out, flags=re.MULTILINE)
        return [float(number) for number in re.findall(r"-?\d+\.\d+", found)]

    assert row("max camber") == [round(result.max_camber, 4), round(result.max_camber_at, 3)]
    assert row("max thickness") == [round(result.max_thickness, 4),
                                    round(result.max_thickness_at, 3)]
    assert row("chord") == pytest.approx([result.chord], rel=1e-6)
    assert row("angle") == [round(result.angle_deg, 2)]
    assert row("LE radius") == [round(result.le_radius, 4)]
    assert row("TE thickness") == [round(result.te_thickness, 4)]
    assert re.search(r"^  input +ordered, 60 points$", out, flags=re.MULTILINE)
    assert out.startswith("e694.dat: fmm, medial, smooth outline, 128 cells")
    # What looks wrong is said, with its stable code.
    assert [f"  warning        {w.code}: {w.detail}" for w in result.warnings] == [
        line for line in out.splitlines() if line.startswith("  warning")]


def test_json_is_the_service_answer(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(E694), "--json", "--method", "heat", "--resolution", "200"]) == 0
    answer = json.loads(capsys.readouterr().out)
    CamberResponse.model_validate(answer)
    heat = camberline.Options(method=camberline.Method.HEAT, resolution=200)
    expected = compute(Section(dat=E694.read_text(), options=Options(heat)), NO_LIMITS)
    assert answer.keys() == expected.keys()
    assert {k: v for k, v in answer.items() if k != "timings_ms"} == {
        k: v for k, v in expected.items() if k != "timings_ms"}
    assert (answer["method"], answer["resolution"]) == ("heat", 200)


def test_chord_normal_convention(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(E694), "--json", "--convention", "chord-normal"]) == 0
    answer = json.loads(capsys.readouterr().out)
    result = camberline.extract_camber(camberline.read_dat(E694.read_text()),
                                       convention="chord-normal")
    assert answer["convention"] == "chord-normal"
    assert answer["max_thickness"]["value"] == pytest.approx(result.max_thickness, abs=1e-12)


def test_png_stacks_the_distance_field_over_the_ridge(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "e694.png"
    assert main([str(E694), "--png", str(out)]) == 0
    assert "max camber" in capsys.readouterr().out  # the table is printed as well
    picture = np.asarray(Image.open(out))
    height, width, _ = picture.shape
    assert width >= 400 and height > width / 3
    top, bottom = picture[: height // 2], picture[height // 2 :]
    assert (picture[0, 0] == 255).all()  # outside the section: white
    camber = np.all(bottom == RIDGE_LEGEND["camber"], axis=-1)
    assert camber.sum() > width / 2  # the camber line runs across the lower image
    assert not np.all(top == RIDGE_LEGEND["camber"], axis=-1).any()
    viridis_yellow = (top[..., 0] > 200) & (top[..., 1] > 200) & (top[..., 2] < 100)
    assert viridis_yellow.any()  # the deepest part of the distance field


def test_refusals_exit_1_with_the_code(tmp_path: Path,
                                       capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(E694), "--plain", "--convention", "chord-normal"]) == 1
    assert "invalid_option" in capsys.readouterr().err
    bad = tmp_path / "bad.dat"
    bad.write_text("a name and nothing else\n")
    assert main([str(bad)]) == 1
    assert f"{bad}: parse_error:" in capsys.readouterr().err


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    for args in ([tmp_path / "missing.dat"], [E694, "--method", "bem"],
                 ["batch", tmp_path, "--out", tmp_path / "o.jsonl", "--shard", "4/4"],
                 ["batch", tmp_path / "missing", "--out", tmp_path / "o.jsonl"]):
        assert camber(*args).returncode == 2


def test_batch_accounts_for_every_file_and_resumes(folder: Path, tmp_path: Path) -> None:
    out = tmp_path / "out" / "results.jsonl"  # the folder is made
    run = camber("batch", folder, "--out", out, "--workers", "2")
    assert run.returncode == 0, run.stderr
    files = len(list(folder.glob("*.dat")))  # the data files and the bad one
    assert run.stdout.startswith(f"{files} files: {files - 1} results, 1 errors, 0 already in")
    assert re.search(r"done in \d+\.\d\d s from the command's start \(\d+ files/s; \d+ "
                     r"files/s once its 2 workers were up\)$", run.stdout.strip())
    found = result_lines(out)
    assert sorted(found) == sorted(p.name for p in folder.glob("*.dat"))
    assert found["zz-bad.dat"]["error"]["code"] == "parse_error"
    assert found["zz-bad.dat"]["error"]["detail"]
    result = camberline.extract_camber(camberline.read_dat(E694.read_text()))
    assert found["e694.dat"]["result"]["max_camber"]["value"] == result.max_camber
    CamberResponse.model_validate(found["e694.dat"]["result"])

    again = camber("batch", folder, "--out", out)
    assert again.stdout.startswith(f"{files} files: 0 results, 0 errors, {files} already in")
    assert len(result_lines(out)) == files

    # An interrupted run: two lines missing and the last one torn mid-write.
    kept = out.read_text().splitlines(keepends=True)[:6]
    out.write_text("".join(kept) + '{"file": "e6')
    redone = set(found) - {json.loads(line)["file"] for line in kept}
    errors = int("zz-bad.dat" in redone)
    resumed = camber("batch", folder, "--out", out)
    assert resumed.stdout.startswith(f"{files} files: {files - 6 - errors} results, "
                                     f"{errors} errors, 6 already in")
    assert sorted(result_lines(out)) == sorted(found)


def test_shards_split_the_folder_in_name_order(folder: Path, tmp_path: Path) -> None:
    names = sorted(p.name for p in folder.glob("*.dat"))
    shards = []
    for index in range(3):
        out = tmp_path / f"shard-{index}.jsonl"
        assert camber("batch", folder, "--out", out, "--shard", f"{index}/3").returncode == 0
        shards.append(sorted(result_lines(out)))
    assert shards == [names[0::3], names[1::3], names[2::3]]


def test_the_jobs_command_line_runs_its_shard(folder: Path, tmp_path: Path) -> None:
    (container,) = yaml.safe_load(JOB.read_text())["spec"]["template"]["spec"]["containers"]
    data = tmp_path / "data"  # the Job's /data volume
    data.mkdir()
    folder.rename(data / "in")
    args = [arg.replace("$(JOB_COMPLETION_INDEX)", "1").replace("/data", str(data))
            for arg in container["args"]]
    run = camber(*args)
    assert run.returncode == 0, run.stderr
    names = sorted(p.name for p in (data / "in").glob("*.dat"))
    assert sorted(result_lines(data / "out" / "results-1.jsonl")) == names[1::4]


def test_a_reader_leaving_early_gets_no_traceback() -> None:
    """``camber f.dat --json | head``: the pipe closes before the answer is written."""
    process = subprocess.Popen([CAMBER, E694, "--json"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE)
    process.stdout.close()  # before the command has even imported the core
    _, errors = process.communicate(timeout=60)
    assert process.returncode == 1
    assert b"Traceback" not in errors and b"BrokenPipe" not in errors
