"""The batch building blocks: shards, resuming, one file's line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from service.api.schemas import CamberOptions
from service.cli.batch import dat_files, file_line, parse_shard, resume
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


def test_file_line_result_and_errors(tmp_path: Path) -> None:
    ok, line = file_line(str(DATA / "e694.dat"), CamberOptions(convention="chord-normal"))
    answer = json.loads(line)
    assert ok and answer["file"] == "e694.dat"
    assert answer["result"]["convention"] == "chord-normal"
    ok, line = file_line(str(DATA / "e694.dat"), CamberOptions(resolution=8))
    assert not ok and json.loads(line)["error"]["code"] == "invalid_option"
    ok, line = file_line(str(tmp_path), CamberOptions())  # a folder: cannot be read
    error = json.loads(line)["error"]
    assert not ok and error["code"] == "internal" and "IsADirectoryError" in error["detail"]
