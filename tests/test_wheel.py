"""The wheel as a stranger installs and runs it.

The wheel is built from the sources alone (what the image's builder copies), installed with
its ``service`` extra into a fresh venv beside decoy top-level packages ``core`` and
``service`` whose import fails, and the venv made read-only. Then a stranger (``nobody``
when the tests run as root, else the current user) with no home directory, in a working
directory it cannot write, runs the ``camber`` command, imports the library, and starts the
service: nothing may need the checkout, a writable venv, a home or a compiler. About a minute,
most of it compiling the kernels and installing the dependencies (from pip's cache when warm).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from collections.abc import Iterator
from importlib.metadata import version
from pathlib import Path

import httpx
import pytest

import camberline
from support.server import free_port
from support.stranger import (
    NOBODY,
    as_stranger,
    make_read_only,
    stranger_env,
    stranger_python,
    workspace,
)

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("pyproject.toml", "setup.py", "README.md", "core", "service")
"""What the wheel is built from: the files the image's builder copies."""
# What an editable install or an earlier build leaves beside the sources.
LEFTOVERS = shutil.ignore_patterns("__pycache__", "*.py[co]", "*.so", "*.c", "*.egg-info")
DATA = ROOT / "tests" / "data" / "e694.dat"
DECOY = "raise ImportError('the decoy top-level package {name!r} was imported')\n"
READY_WITHIN_S = 30.0  # generous: bench/startup.py reports the real time


@pytest.fixture(scope="module")
def root() -> Iterator[Path]:
    with workspace("camber-wheel-") as path:
        yield path


@pytest.fixture(scope="module")
def wheel(root: Path) -> Path:
    source = root / "source"
    source.mkdir()
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, source / name, ignore=LEFTOVERS)
        else:
            shutil.copy2(ROOT / name, source / name)
    dist = root / "dist"
    run([sys.executable, "-m", "pip", "wheel", str(source), "--no-deps", "-w", str(dist)],
        timeout=600)
    (built,) = dist.glob("*.whl")
    return built


@pytest.fixture(scope="module")
def stranger(root: Path, wheel: Path) -> dict:
    """The venv, frozen read-only, and how to run its commands as the stranger."""
    python = stranger_python()
    if python is None:
        pytest.skip("no Python {}.{} that the unprivileged user can run (one under a home "
                    "directory of mode 0700 will not do; on Debian: apt-get install "
                    "python3)".format(*sys.version_info[:2]))
    venv = root / "venv"
    # No pip in the venv (as in the image): this process's pip installs into it.
    run([python, "-m", "venv", "--without-pip", str(venv)], timeout=120)
    run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install",
         "--disable-pip-version-check", f"{wheel}[service]"], timeout=900)
    site = Path(run([str(venv / "bin" / "python"), "-c",
                     "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).strip())
    for name in ("core", "service"):
        (site / name).mkdir()
        (site / name / "__init__.py").write_text(DECOY.format(name=name))
    data = root / "data"
    data.mkdir()
    shutil.copy2(DATA, data / DATA.name)
    (root / "cwd").mkdir()
    (root / "tmp").mkdir()
    make_read_only(root)  # the home below cannot be created either
    # A /tmp of its own, as the containers mount one: what the service leaves there (its
    # fork server's socket) goes with the rest.
    (root / "tmp").chmod(0o1777)
    env = stranger_env(venv, root / "no-home", TMPDIR=str(root / "tmp"))
    return {"venv": venv, "site": site, "data": data / DATA.name,
            "kwargs": {"cwd": root / "cwd", "env": env, **as_stranger()}}


def run(command: list[str], timeout: float = 120, **kwargs) -> str:
    """Run ``command``; its stdout, or a failure with everything it printed."""
    done = subprocess.run(command, capture_output=True, text=True, timeout=timeout,
                          check=False, **kwargs)
    assert done.returncode == 0, f"{command}: exit {done.returncode}\n{done.stdout}{done.stderr}"
    return done.stdout


def test_wheel_holds_only_the_camberline_package(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    dist_info = f"camberline-{version('camberline')}.dist-info"
    assert {name.split("/")[0] for name in names} == {"camberline", dist_info}
    assert zipfile.Path(wheel, f"{dist_info}/top_level.txt").read_text().split() == ["camberline"]
    (kernels,) = (name for name in names if name.startswith("camberline/_compiled."))
    assert kernels.endswith(".so")  # compiled, and no sources of it shipped beside it
    assert "camberline/service/api/demo.html" in names


def test_camber_command_as_a_stranger(stranger):
    answer = json.loads(run([str(stranger["venv"] / "bin" / "camber"), str(stranger["data"]),
                             "--json"], **stranger["kwargs"]))
    expected = camberline.extract_camber(camberline.read_dat(DATA.read_text()))
    assert answer["max_camber"]["value"] > 0
    assert answer["max_camber"]["value"] == pytest.approx(expected.max_camber, rel=1e-6)
    assert answer["max_thickness"]["value"] == pytest.approx(expected.max_thickness, rel=1e-6)
    assert len(answer["camber"]) == len(expected.camber)


def test_library_as_a_stranger(stranger):
    snippet = ("import json, os, camberline; result = camberline.extract_camber("
               "camberline.naca('4412')); print(json.dumps([os.geteuid(), camberline.__file__, "
               "result.max_camber]))")
    uid, where, max_camber = json.loads(run([str(stranger["venv"] / "bin" / "python"), "-c",
                                             snippet], **stranger["kwargs"]))
    assert uid == (NOBODY if os.geteuid() == 0 else os.geteuid())
    assert Path(where).is_relative_to(stranger["site"])  # the wheel's, not the checkout's
    assert max_camber == pytest.approx(
        camberline.extract_camber(camberline.naca("4412")).max_camber, rel=1e-6)


def test_service_is_ready_as_a_stranger(stranger, tmp_path):
    port = free_port()
    url = f"http://127.0.0.1:{port}/readyz"
    # Appending: the service writes through the same open file that is read back here.
    with (tmp_path / "stderr").open("a+") as log:
        service = subprocess.Popen(
            [str(stranger["venv"] / "bin" / "camber-service"), "--host", "127.0.0.1",
             "--port", str(port)], stdout=subprocess.DEVNULL, stderr=log, text=True,
            **stranger["kwargs"])
        try:
            status = wait_ready(url, service, READY_WITHIN_S)
            log.seek(0)
            assert status == 200, f"/readyz answered {status}\n{log.read()}"
        finally:
            service.send_signal(signal.SIGTERM)
            try:
                service.wait(timeout=15)
            except subprocess.TimeoutExpired:
                service.kill()
                service.wait()
        log.seek(0)
        # uvicorn shuts down cleanly, then dies of the signal it caught, as it was meant to.
        assert service.returncode in (0, -signal.SIGTERM), log.read()
        assert "Traceback" not in log.read()


def wait_ready(url: str, service: subprocess.Popen, within_s: float) -> int | None:
    """The first status of ``url`` other than 503, polled until ``within_s`` have passed
    (None if nothing answered); stops early should the service exit."""
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline and service.poll() is None:
        try:
            status = httpx.get(url, timeout=2).status_code
        except httpx.TransportError:
            status = None
        if status not in (None, 503):
            return status
        time.sleep(0.05)
    return None
