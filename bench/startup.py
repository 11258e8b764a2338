"""Start-up benchmark: install, first extraction and service readiness in new venvs (not a test).

For a source tree (default this checkout; ``--source DIR`` another, such as a ``git worktree``
of an older commit), each block below in a new temporary venv of its own, installed from a new
copy of the tree as a fresh clone holds it (its files that git tracks or would; none of what
builds leave beside them, which would spare the install its compiling, and no cache that a
block before left in it):

- the install, ``pip install 'SOURCE[service]'`` (plain ``SOURCE`` for a tree without that
  extra, whose base install was the service; ``--editable``: ``pip install -e``, as a README
  may say); pip's cache is taken to be warm, as on any machine that installed these
  dependencies before (the first install ever downloads them and builds scikit-fmm, which
  ships only an sdist): two installs are timed, in two venvs;
- the first ``camber tests/data/e694.dat`` after the install, the whole process timed (for a
  version that compiles its kernels at run time, into an empty cache), then later runs of
  it, each a new process (the median of ``--runs``);
- in the other venv, ``camber-service`` from its start to ``/readyz`` answering 200, polled
  every 20 ms: its first start after the install, and later starts (the median);
- as a stranger, as in a container: the venv made read-only (``chmod -R a-w``; an editable
  install's tree too), HOME a directory that does not exist, the working directory not
  writable and TMPDIR a directory of its own (one for the command, another for the service);
  the stranger is ``nobody`` (uid 65534) when this runs as root, else the current user. That
  venv is made by a Python the stranger can run: a Python under ``/root`` (pyenv's) cannot be
  run by ``nobody``, root's home being mode 0700, so by default it is the system's Python of
  the same minor version (Debian's ``/usr/bin/python3.11``), or ``--stranger-python``.

``--env NAME=VALUE`` (repeatable) is set in every run; ``{TMPDIR}`` in VALUE is the block's
own temporary directory (``--env 'NUMBA_CACHE_DIR={TMPDIR}/numba'``, as the image of the numba
version set it). The table gives each figure (wall seconds, the median where there are
several) and the goal it is held to, and the CPU time the processes took for it (at
``/readyz``'s 200, the service and every process below it): where others load the machine,
the wall times grow and the CPU times much less. A step that failed is reported with the end
of what it printed.

    .venv/bin/python bench/startup.py [--source DIR] [--editable] [--runs 3] [--python PY]
        [--stranger-python PY] [--env NAME=VALUE ...]
"""

from __future__ import annotations

import argparse
import os
import resource
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
import urllib.error
import urllib.request
from collections.abc import Callable, Sequence
from contextlib import suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from support.processes import cpu_seconds, descendants
from support.server import free_port
from support.stranger import (
    NOBODY,
    SYSTEM_PATH,
    as_stranger,
    make_read_only,
    stranger_env,
    stranger_python,
    workspace,
)

ROOT = Path(__file__).resolve().parents[1]
DATA = Path("tests") / "data" / "e694.dat"
POLL_S = 0.02
PROCESS_TIMEOUT_S = 900.0  # a numba version compiles for most of a minute, longer as nobody
STOP_TIMEOUT_S = 30.0
# Goals of the compiled version (seconds): first extraction in a new environment, compiling
# included; every later process's first extraction; the service ready; ready in a container.
GOAL_FIRST_S, GOAL_LATER_S, GOAL_READY_S, GOAL_CONTAINER_S = 10.0, 1.5, 3.0, 5.0


@dataclass
class Figure:
    """One row of the table: its samples in seconds, or why there are none."""

    label: str
    goal_s: float | None = None
    samples: list[float] = field(default_factory=list)
    cpu_s: list[float] = field(default_factory=list)
    error: str | None = None

    @property
    def seconds(self) -> float | None:
        return statistics.median(self.samples) if self.samples else None

    @property
    def cpu(self) -> float | None:
        return statistics.median(self.cpu_s) if self.cpu_s else None


@dataclass
class Install:
    """What each block installs, and how."""

    source: Path
    editable: bool

    def shown(self) -> str:
        """The command, with SOURCE for the tree."""
        spec = install_spec(self.source).replace(str(self.source), "SOURCE")
        return f"pip install {'-e ' if self.editable else ''}{shlex.quote(spec)}"


@dataclass
class Runner:
    """How one block runs its commands: as whom, where, with which environment."""

    venv: Path
    kwargs: dict[str, Any]

    def path(self, name: str) -> str:
        return str(self.venv / "bin" / name)


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", type=Path, default=ROOT,
                        help="the tree to install (default: this checkout)")
    parser.add_argument("--editable", action="store_true",
                        help="pip install -e (an editable install of each copy)")
    parser.add_argument("--runs", type=int, default=3, help="later runs of each (default 3)")
    parser.add_argument("--python", default=getattr(sys, "_base_executable", sys.executable),
                        help="the Python of the privileged venvs (default: this one's base)")
    parser.add_argument("--stranger-python",
                        help="the Python of the stranger's venv (default: one of the same "
                        "minor version that the stranger can run)")
    parser.add_argument("--env", action="append", default=[], metavar="NAME=VALUE",
                        help="set in every run; {TMPDIR} is the block's temporary directory")
    args = parser.parse_args(argv)
    source = args.source.resolve()
    extra = dict(_assignment(item, parser) for item in args.env)
    data = source / DATA if (source / DATA).is_file() else ROOT / DATA
    python_version = _python_version(args.python)
    stranger = args.stranger_python or stranger_python(python_version)
    if stranger is None:
        parser.error("no Python {}.{} that the stranger can run; name one with "
                     "--stranger-python".format(*python_version))

    load_at_start = os.getloadavg()[0]
    with workspace("camber-startup-") as root:
        shutil.copy2(data, root / data.name)
        data = root / data.name
        spec = Install(source, args.editable)
        install = Figure("install: pip install SOURCE (median of the 2 venvs)")
        install_s, extractions = first_extractions(root / "cli", args.python, spec, data,
                                                   args.runs, extra)
        install.samples.append(install_s)
        install_s, starts = readiness(root / "service", args.python, spec, args.runs, extra)
        install.samples.append(install_s)
        figures = [install, *extractions, *starts,
                   *as_a_stranger(root / "stranger", stranger, spec, data, args.runs, extra)]
    print_report(spec, args.python, stranger, extra, figures,
                 (load_at_start, os.getloadavg()[0]))


def clone(source: Path, to: Path) -> Path:
    """``to``, holding the files of ``source`` that git tracks or would track, as they are."""
    listed = subprocess.run(["git", "-C", str(source), "ls-files", "-z", "--cached", "--others",
                             "--exclude-standard"], capture_output=True, check=True).stdout
    for name in filter(None, listed.decode().split("\0")):
        if (source / name).is_file():  # not a file deleted but still tracked
            (to / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source / name, to / name)
    return to


def install_spec(source: Path) -> str:
    """What ``pip install`` is given: the tree with its service extra, if it has one."""
    project = tomllib.loads((source / "pyproject.toml").read_text())["project"]
    return f"{source}[service]" if "service" in project.get("optional-dependencies", {}) \
        else str(source)


def first_extractions(block: Path, python: str, spec: Install, data: Path, runs: int,
                      extra: dict[str, str]) -> tuple[float, list[Figure]]:
    """Install into a new venv, then run ``camber FILE`` once and ``runs`` times more; the
    install's time, and the figures."""
    runner = _own_runner(block, python, extra)
    install_s = _install(runner.venv, block, spec)
    first = Figure("first `camber e694.dat` after install", GOAL_FIRST_S)
    later = Figure(f"later `camber e694.dat`, new process (median of {runs})", GOAL_LATER_S)
    _sample(first, lambda: extraction_s(runner, data))
    for _ in range(runs):
        _sample(later, lambda: extraction_s(runner, data))
    return install_s, [first, later]


def readiness(block: Path, python: str, spec: Install, runs: int,
              extra: dict[str, str]) -> tuple[float, list[Figure]]:
    """Install into another new venv, then start the service once and ``runs`` times more;
    the install's time, and the figures."""
    runner = _own_runner(block, python, extra)
    install_s = _install(runner.venv, block, spec)
    first = Figure("service start to /readyz 200: first after install", GOAL_READY_S)
    later = Figure(f"service start to /readyz 200: later (median of {runs})", GOAL_READY_S)
    _sample(first, lambda: ready_s(runner))
    for _ in range(runs):
        _sample(later, lambda: ready_s(runner))
    return install_s, [first, later]


def as_a_stranger(block: Path, python: str, spec: Install, data: Path, runs: int,
                  extra: dict[str, str]) -> list[Figure]:
    """Install into a new venv of ``python``, make it read-only, and run both as a stranger."""
    block.mkdir()
    venv = block / "venv"
    _make_venv(python, venv)
    install = Figure("stranger: install (as this user, then chmod -R a-w)")
    install.samples.append(_install(venv, block, spec))
    # A temporary directory for the command and another for the service, as two containers
    # would have: what one leaves in its own (a cache of compiled kernels, say) the other's
    # first start does not find.
    for name in ("cwd", "tmp-camber", "tmp-service"):
        (block / name).mkdir()
    make_read_only(block)
    runners = []
    for name in ("tmp-camber", "tmp-service"):
        (block / name).chmod(0o1777)
        tmp = str(block / name)
        env = stranger_env(venv, block / "no-home", TMPDIR=tmp, **_expand(extra, tmp))
        runners.append(Runner(venv, {"cwd": block / "cwd", "env": env, **as_stranger()}))
    command, service = runners
    first = Figure("stranger: first `camber e694.dat`", GOAL_FIRST_S)
    later = Figure(f"stranger: later `camber e694.dat` (median of {runs})", GOAL_LATER_S)
    ready = Figure("stranger: service start to /readyz 200: first", GOAL_CONTAINER_S)
    ready_later = Figure(f"stranger: service start to /readyz 200: later (median of {runs})",
                         GOAL_CONTAINER_S)
    _sample(first, lambda: extraction_s(command, data))
    for _ in range(runs):
        _sample(later, lambda: extraction_s(command, data))
    _sample(ready, lambda: ready_s(service))
    for _ in range(runs):
        _sample(ready_later, lambda: ready_s(service))
    return [install, first, later, ready, ready_later]


def extraction_s(runner: Runner, data: Path) -> tuple[float, float]:
    """Wall and CPU time of one ``camber FILE`` process, from its start to its exit."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run([runner.path("camber"), str(data)], capture_output=True, text=True,
                          timeout=PROCESS_TIMEOUT_S, check=False, **runner.kwargs)
    elapsed = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0 or "max camber" not in done.stdout:
        raise StepError(f"camber exited {done.returncode}", done.stdout + done.stderr)
    return elapsed, after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime


def ready_s(runner: Runner) -> tuple[float, float]:
    """Seconds from the start of ``camber-service`` to its first 200 on ``/readyz``, and the
    CPU time its processes had taken by then; the service is then stopped."""
    port = free_port()
    url = f"http://127.0.0.1:{port}/readyz"
    with tempfile.TemporaryFile("a+") as log:  # appended to by the service, read back here
        started = time.perf_counter()
        service = subprocess.Popen(
            [runner.path("camber-service"), "--host", "127.0.0.1", "--port", str(port)],
            stdout=subprocess.DEVNULL, stderr=log, **runner.kwargs)
        try:
            while time.perf_counter() - started < PROCESS_TIMEOUT_S:
                if service.poll() is not None:
                    log.seek(0)
                    raise StepError(f"camber-service exited {service.returncode}", log.read())
                if _answers_200(url):
                    return time.perf_counter() - started, _tree_cpu_s(service.pid)
                time.sleep(POLL_S)
            raise StepError(f"not ready in {PROCESS_TIMEOUT_S:.0f} s", "")
        finally:
            _stop(service)


class StepError(Exception):
    """A measured command failed: the figure is reported as failed, with its output."""

    def __init__(self, what: str, output: str) -> None:
        super().__init__(what)
        self.output = output


def print_report(spec: Install, python: str, stranger: str, extra: dict[str, str],
                 figures: list[Figure], load: tuple[float, float]) -> None:
    who = f"uid {NOBODY}" if os.geteuid() == 0 else f"uid {os.geteuid()} (this user)"
    print(f"source   {_describe(spec.source)}, a copy in each venv's block: {spec.shown()}")
    print(f"python   {_python_text(python)}; stranger ({who}): {_python_text(stranger)}")
    # Others' work on the machine slows every figure: the load says how busy it was.
    print(f"machine  {os.cpu_count()} CPUs, load average {load[0]:.2f} at the start, "
          f"{load[1]:.2f} at the end; pip's cache warm; each block in a new venv")
    if extra:
        print("env      " + " ".join(f"{k}={shlex.quote(v)}" for k, v in extra.items()))
    print()
    width = max(len(f.label) for f in figures)
    print(f"{'':{width}}  {'seconds':>8}  {'goal':>6}  {'CPU s':>6}  samples")
    for figure in figures:
        seconds = "failed" if figure.seconds is None else f"{figure.seconds:.2f}"
        goal = "" if figure.goal_s is None else f"<= {figure.goal_s:g}"
        cpu = "" if figure.cpu is None else f"{figure.cpu:.2f}"
        samples = ", ".join(f"{s:.2f}" for s in figure.samples) if len(figure.samples) > 1 \
            else ""
        print(f"{figure.label:{width}}  {seconds:>8}  {goal:>6}  {cpu:>6}  {samples}".rstrip())
    for figure in figures:
        if figure.error:
            print(f"\n{figure.label}: {figure.error}")


def _sample(figure: Figure, measure: Callable[[], tuple[float, float]]) -> None:
    # A failure is reported once, with the tail of what the command printed.
    try:
        wall_s, cpu_s = measure()
    except StepError as error:
        if figure.error is None:
            tail = "\n".join(error.output.strip().splitlines()[-6:])
            figure.error = f"{error}\n{tail}".strip()
        return
    figure.samples.append(wall_s)
    figure.cpu_s.append(cpu_s)


def _tree_cpu_s(pid: int) -> float:
    # A process may end between the listing and the reading: it is then left out (its time
    # is its parent's once waited for).
    processes = {pid}
    with suppress(FileNotFoundError):
        processes |= descendants(pid)
    total = 0.0
    for process in processes:
        with suppress(FileNotFoundError, ProcessLookupError):
            total += cpu_seconds(process)
    return total


def _own_runner(block: Path, python: str, extra: dict[str, str]) -> Runner:
    block.mkdir()
    (block / "tmp").mkdir()
    venv = block / "venv"
    _make_venv(python, venv)
    tmp = str(block / "tmp")
    # Nothing of this process's own environment that would change what is measured.
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "NUMBA_", "CAMBER_", "VIRTUAL_ENV"))}
    env.update(PATH=f"{venv / 'bin'}:{env.get('PATH', SYSTEM_PATH)}", TMPDIR=tmp,
               **_expand(extra, tmp))
    return Runner(venv, {"cwd": block, "env": env})


def _make_venv(python: str, venv: Path) -> None:
    done = subprocess.run([python, "-m", "venv", str(venv)], capture_output=True, text=True,
                          check=False)
    if done.returncode != 0:
        sys.exit(f"{python} -m venv failed (on Debian: apt-get install python3-venv)\n"
                 f"{done.stdout}{done.stderr}")


def _install(venv: Path, block: Path, spec: Install) -> float:
    # The copy is not timed: a clone is there before its install.
    target = install_spec(clone(spec.source, block / "source"))
    started = time.perf_counter()
    done = subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "-q",
                           "--disable-pip-version-check", *(["-e"] if spec.editable else []),
                           target], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"{spec.shown()} failed\n{done.stdout}{done.stderr}")
    return time.perf_counter() - started


def _answers_200(url: str) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=1) as response:
            return response.status == 200
    except (urllib.error.URLError, ConnectionError, TimeoutError):
        return False  # not listening yet, or 503 while no worker answers


def _stop(service: subprocess.Popen) -> None:
    if service.poll() is None:
        service.send_signal(signal.SIGTERM)
        try:
            service.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            service.kill()
            service.wait()


def _assignment(item: str, parser: argparse.ArgumentParser) -> tuple[str, str]:
    name, equals, value = item.partition("=")
    if not equals or not name:
        parser.error(f"--env wants NAME=VALUE, not {item!r}")
    return name, value


def _expand(extra: dict[str, str], tmp: str) -> dict[str, str]:
    return {name: value.replace("{TMPDIR}", tmp) for name, value in extra.items()}


def _python_version(python: str) -> tuple[int, int]:
    out = subprocess.run([python, "-c", "import sys; print(*sys.version_info[:2])"],
                         capture_output=True, text=True, check=True).stdout.split()
    return int(out[0]), int(out[1])


def _python_text(python: str) -> str:
    out = subprocess.run([python, "-c", "import platform; print(platform.python_version())"],
                         capture_output=True, text=True, check=True).stdout.strip()
    return f"{out} ({python})"


def _describe(source: Path) -> str:
    done = subprocess.run(["git", "-C", str(source), "describe", "--always", "--dirty"],
                          capture_output=True, text=True, check=False)
    return f"{done.stdout.strip()} ({source.name})" if done.returncode == 0 else str(source)


if __name__ == "__main__":
    main()
