"""The batch building blocks: shards, resuming, the lines, the local run on the pool."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path

import pytest

import camberline
from camberline.service.api.schemas import CamberResponse, Problem
from camberline.service.cli.batch import (
    Outcome,
    compute_locally,
    dat_files,
    error_line,
    parse_shard,
    result_line,
    resume,
)
from camberline.service.cli.command import main
from camberline.service.compute.task import Options
from support.truth import DATA


@pytest.mark.parametrize("text, shard", [("0/1", (0, 1)), ("3/4", (3, 4)), ("10/12", (10, 12))])
def test_parse_shard(text: str, shard: tuple[int, int]) -> None:
    assert parse_shard(text) == shard


@pytest.mark.parametrize("text", ["4/4", "1", "-1/4", "a/b", "1/0", "1/2/3", ""])
def test_parse_shard_refuses(text: str) -> None:
    with pytest.raises(ValueError, match="i/n"):
        parse_shard(text)


def test_dat_files_in_name_order_by_shard(tmp_path: Path) -> None:
    for name in ("b.dat", "A.DAT", "c.dat", "notes.txt", "d.dat"):
        (tmp_path / name).write_text("x")
    (tmp_path / "e.dat").mkdir()  # a folder, not a file
    assert [p.name for p in dat_files(tmp_path)] == ["A.DAT", "b.dat", "c.dat", "d.dat"]
    assert [p.name for p in dat_files(tmp_path, (1, 2))] == ["b.dat", "d.dat"]


def test_resume_cuts_a_torn_line(tmp_path: Path) -> None:
    out = tmp_path / "results.jsonl"
    assert resume(out) == set()
    out.write_text('{"file": "a.dat", "result": {}}\n\n{"file": "b.dat", "error": {}}\n{"fi')
    assert resume(out) == {"a.dat", "b.dat"}
    assert out.read_text().endswith('"error": {}}\n')
    assert resume(out) == {"a.dat", "b.dat"}


def test_lines_are_one_json_object_each() -> None:
    assert json.loads(result_line("a b.dat", b'{"chord":1.0}').line) == {
        "file": "a b.dat", "result": {"chord": 1.0}}
    assert json.loads(error_line("c.dat", {"code": "parse_error"}).line) == {
        "file": "c.dat", "error": {"code": "parse_error"}}


def local_run(files: list[Path], options: Options) -> dict[str, tuple[bool, dict]]:
    outcomes: list[Outcome] = []
    assert asyncio.run(compute_locally(files, options, 2, outcomes.append)) > 0
    lines = {line["file"]: (ok, line) for ok, line in
             ((ok, json.loads(line)) for ok, line in outcomes)}
    assert len(lines) == len(files)
    return lines


def test_a_local_run_answers_as_the_service_does(tmp_path: Path) -> None:
    bad = tmp_path / "bad.dat"
    bad.write_text("not an airfoil\n")
    lines = local_run([DATA / "e694.dat", bad, tmp_path],  # a folder: cannot be read
                      Options(camberline.Options(convention="chord-normal")))
    ok, line = lines["e694.dat"]
    assert ok and line["result"]["convention"] == "chord-normal"
    CamberResponse.model_validate(line["result"])
    ok, line = lines["bad.dat"]
    assert not ok and Problem.model_validate(line["error"]).model_dump(exclude_none=True) == {
        "type": "urn:camberline:problem:parse_error", "title": "Invalid airfoil outline",
        "status": 422, "detail": line["error"]["detail"], "code": "parse_error"}
    ok, line = lines[tmp_path.name]
    assert not ok and (line["error"]["status"], line["error"]["code"]) == (500, "internal")
    # In the user's terms, not the exception's name ("IsADirectoryError: ..." before).
    assert line["error"]["detail"] == "the file cannot be read: Is a directory"


def test_options_out_of_range_are_refused_before_any_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "results.jsonl"
    assert main(["batch", str(DATA), "--out", str(out), "--resolution", "8"]) == 1
    assert "invalid_option: resolution must be" in capsys.readouterr().err
    assert not out.exists()


def test_nothing_to_do_starts_no_worker() -> None:
    assert asyncio.run(compute_locally([], Options(), 2, print)) == 0
