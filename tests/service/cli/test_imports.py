"""The ``camber`` command without the web stack: FastAPI and pydantic cannot even be imported."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from support.truth import DATA
from support.wings import Wing

# Any import of these fails, as where they are not installed; then the command runs.
SCRIPT = """
import importlib.abc, sys

class Absent(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {"fastapi", "starlette", "pydantic", "pydantic_core"}:
            raise ImportError(f"{name} is not installed")
        return None

sys.meta_path.insert(0, Absent())
from camberline.service.cli import main
status = main(sys.argv[1:])
assert "httpx" not in sys.modules, "the HTTP client is for --url only"
sys.exit(status)
"""


def run(*args: str | Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", SCRIPT, *map(str, args)],
                          capture_output=True, text=True, timeout=120, check=False)


def test_one_file_without_the_web_stack() -> None:
    done = run(DATA / "e694.dat", "--json")
    assert done.returncode == 0, done.stderr
    assert '"max_camber"' in done.stdout


def test_a_batch_without_the_web_stack(tmp_path: Path) -> None:
    folder = tmp_path / "in"
    folder.mkdir()
    for name in ("e694.dat", "ag25.dat"):
        (folder / name).write_bytes((DATA / name).read_bytes())
    done = run("batch", folder, "--out", tmp_path / "out.jsonl", "--workers", "1")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("2 files: 2 results, 0 errors")


def test_a_surface_without_the_web_stack(tmp_path: Path) -> None:
    sections = tmp_path / "wing.json"
    sections.write_text(json.dumps([section.tolist() for section in Wing().sections()[::10]]))
    done = run("surface", sections, "--workers", "1", "--out", tmp_path / "surface.obj")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("wing.json: 3 stations (3 with a camber line)")
