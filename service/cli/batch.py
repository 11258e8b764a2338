"""``camber batch``: every ``.dat`` file of a folder to one JSON line, on the service's pool.

A line is ``{"file": name, "result": answer}``, the answer being that of ``POST /v1/camber``,
or ``{"file": name, "error": problem}``, the problem document the service would send: the
same lines whether the files are computed here or (``--url``) by a service. The output file
is appended to and the files already in it are skipped, so an interrupted run resumes where
it stopped; a shard ``i/n`` takes the files whose index in name order is ``i`` modulo ``n``,
so that the pods of an Indexed Job split a folder without talking to each other.
"""

from __future__ import annotations

import asyncio
import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, BinaryIO, NamedTuple

import orjson
from tqdm import tqdm

import camberline

from ..compute import ComputePool, worker
from ..compute.task import NO_LIMITS, Options, Section, compute_each_json
from ..problems import FAILURES, ServiceError, problem

_IMPORTED = time.perf_counter()
_FILES_PER_TASK = 8
"""Files handed to a worker at once, at most."""

__all__ = [
    "Outcome", "ResultFile", "compute_locally", "dat_files", "error_line", "parse_shard",
    "process_seconds", "result_line", "resume",
]


class Outcome(NamedTuple):
    """One file's JSON line and whether it holds a result (else an error)."""

    ok: bool
    line: bytes


def result_line(name: str, answer: bytes) -> Outcome:
    """The line of file ``name`` answered with ``answer``, the JSON of ``POST /v1/camber``'s
    answer, spliced in as it is.

    Examples
    --------
    >>> result_line("a.dat", b'{"chord":1.0}').line
    b'{"file":"a.dat","result":{"chord":1.0}}'
    """
    return Outcome(True, b'{"file":' + orjson.dumps(name) + b',"result":' + answer + b"}")


def error_line(name: str, document: dict[str, Any]) -> Outcome:
    """The line of file ``name`` refused with the problem ``document``.

    Examples
    --------
    >>> error_line("a.dat", {"code": "parse_error"}).line
    b'{"file":"a.dat","error":{"code":"parse_error"}}'
    """
    return Outcome(False, orjson.dumps({"file": name, "error": document}))


def parse_shard(text: str) -> tuple[int, int]:
    """``"i/n"`` as ``(i, n)``.

    Raises
    ------
    ValueError
        Not two integers with ``0 <= i < n``.

    Examples
    --------
    >>> parse_shard("1/4")
    (1, 4)
    """
    index, _, count = text.partition("/")
    if not (index.isdigit() and count.isdigit() and int(index) < int(count)):
        raise ValueError(f"a shard is i/n with 0 <= i < n, not {text!r}")
    return int(index), int(count)


def dat_files(folder: Path, shard: tuple[int, int] = (0, 1)) -> list[Path]:
    """The ``.dat`` files of ``folder`` (any case of the suffix) in this shard, in name order."""
    files = sorted((path for path in folder.iterdir()
                    if path.suffix.lower() == ".dat" and path.is_file()), key=lambda p: p.name)
    index, count = shard
    return files[index::count]


def resume(out: Path) -> set[str]:
    """Names of the files already recorded in ``out``, ready to be appended to.

    A last line without its newline was torn by an interrupted run: it is cut off, and its
    file is done again.
    """
    if not out.exists():
        return set()
    data = out.read_bytes()
    complete = data.rfind(b"\n") + 1
    if complete < len(data):
        with out.open("r+b") as file:
            file.truncate(complete)
    return {orjson.loads(line)["file"] for line in data[:complete].splitlines() if line.strip()}


def process_seconds() -> float:
    """Seconds since this process started (by the kernel's clock of it, in clock ticks, on
    Linux; elsewhere since this module was imported): what a batch's rate counts from.

    Examples
    --------
    >>> 0.0 < process_seconds() < 1e5
    True
    """
    try:
        stat = Path("/proc/self/stat").read_text()
        started = int(stat[stat.rindex(")") + 2:].split()[19]) / os.sysconf("SC_CLK_TCK")
        return float(Path("/proc/uptime").read_text().split()[0]) - started
    except (OSError, ValueError, IndexError):
        return time.perf_counter() - _IMPORTED


async def compute_locally(files: Sequence[Path], options: Options, workers: int,
                          record: Callable[[Outcome], None]) -> float:
    """Compute ``files`` on a pool of ``workers`` processes set up as the service's, and
    ``record`` each outcome as it comes (in completion order).

    Returns
    -------
    float
        Seconds spent starting the workers (their fork server imports the core).
    """
    if not files:
        return 0.0
    # A second task waits behind each running one: a worker coming free is handed the next
    # files at once, not when its lane has recorded the last ones. A task holds a few files
    # (each hand-over costs this process time on the cores the workers share), few enough
    # that the lanes finish together.
    started = time.perf_counter()
    async with ComputePool(workers, capacity=2 * workers, initializer=worker.initialize,
                           preload=worker.PRELOAD) as pool:
        startup_s = time.perf_counter() - started
        size = max(1, min(_FILES_PER_TASK, len(files) // (4 * pool.capacity)))
        queue = iter([files[at:at + size] for at in range(0, len(files), size)])

        async def lane() -> None:
            for group in queue:  # shared: each lane takes the next files
                for outcome in await _outcomes(pool, group, options):
                    record(outcome)

        async with pool.reserve(pool.capacity) as lanes, asyncio.TaskGroup() as group:
            for _ in range(lanes):
                group.create_task(lane())
    return startup_s


async def _outcomes(pool: ComputePool, paths: Sequence[Path], options: Options
                    ) -> list[Outcome]:
    read: dict[int, Section] = {}
    outcomes: list[Outcome | None] = []
    for path in paths:
        try:
            # Read as the upload endpoint does: undecodable bytes only occur in text lines.
            read[len(outcomes)] = Section(dat=camberline.decode_text(path.read_bytes()),
                                          options=options)
            outcomes.append(None)
        except OSError as error:  # one unreadable file must not stop the whole batch
            outcomes.append(error_line(path.name, problem(ServiceError(
                f"the file cannot be read: {error.strerror or error}"))))
    try:
        answers: list[bytes | Exception] = await pool.call(
            compute_each_json, list(read.values()), NO_LIMITS)
    except Exception as error:  # the task as a whole (a worker lost): each of its files
        answers = [error] * len(read)
    for at, answer in zip(read, answers, strict=True):
        outcomes[at] = _outcome(paths[at].name, answer)
    return [outcome for outcome in outcomes if outcome is not None]


def _outcome(name: str, answer: bytes | Exception) -> Outcome:
    if isinstance(answer, bytes):
        return result_line(name, answer)
    if isinstance(answer, FAILURES):
        return error_line(name, problem(answer))
    # A bug is recorded as the service would answer it.
    return error_line(name, problem(ServiceError(f"an internal error: {answer}")))


class ResultFile:
    """The output JSON Lines file, appended to line by line, with counts and a progress bar
    on stderr; opened with its first line, so that a run that records nothing (a service
    that cannot be reached) leaves no file behind."""

    def __init__(self, path: Path, total: int) -> None:
        self.results = self.errors = 0
        self._path = path
        self._file: BinaryIO | None = None
        self._bar = tqdm(total=total, unit="file", file=sys.stderr)

    def write(self, outcome: Outcome) -> None:
        """Append one file's line."""
        if self._file is None:
            self._file = self._path.open("ab")
        self._file.write(outcome.line + b"\n")
        if outcome.ok:
            self.results += 1
        else:
            self.errors += 1
        self._bar.update()

    def __enter__(self) -> ResultFile:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        self._bar.close()
        if self._file is not None:
            self._file.close()
