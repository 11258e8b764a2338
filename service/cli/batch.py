"""``camber batch``: every ``.dat`` file of a folder to one JSON line, on a local process pool.

A line is ``{"file": name, "result": answer}``, the answer being that of ``POST /v1/camber``,
or ``{"file": name, "error": {"code": ..., "detail": ...}}``. The output file is appended to
and the files already in it are skipped, so an interrupted run resumes where it stopped; a
shard ``i/n`` takes the files whose index in name order is ``i`` modulo ``n``, so that the pods
of an Indexed Job split a folder without talking to each other.
"""

from __future__ import annotations

import functools
import math
import multiprocessing
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType
from typing import NamedTuple

import orjson
from tqdm import tqdm

from core.errors import CamberError

from ..api.schemas import CamberOptions, CamberRequest
from ..compute import task as worker

__all__ = [
    "NO_LIMITS", "Outcome", "ResultFile", "dat_files", "file_line", "local_outcomes",
    "parse_shard", "resume",
]

NO_LIMITS = worker.Limits(max_points=sys.maxsize, max_resolution=sys.maxsize)
"""A local run has no service limits: only the core's own option ranges apply."""

_MAX_CHUNK = 16
"""Files per pool task at most: ~80 ms of work per round trip, and short enough a last task
that the workers finish together (measured on the UIUC sample: 2-file tasks lose a quarter
of the throughput, 8 to 32 are alike)."""


class Outcome(NamedTuple):
    """One file's JSON line and whether it holds a result (else an error)."""

    ok: bool
    line: str


def parse_shard(text: str) -> tuple[int, int]:
    """``"i/n"`` as ``(i, n)``.

    Raises
    ------
    ValueError
        Not two integers with ``0 <= i < n``.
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


def file_line(path: str, options: CamberOptions) -> Outcome:
    """The outcome of one file; runs in a pool worker, so only a short string travels back."""
    try:
        # Read as the upload endpoint does: undecodable bytes only occur in text lines.
        text = Path(path).read_bytes().decode("utf-8", errors="replace")
        body = {"result": worker.compute(CamberRequest(dat=text, options=options), NO_LIMITS)}
    except CamberError as error:
        body = {"error": {"code": error.code, "detail": error.message}}
    except Exception as error:  # one unreadable file or bug must not stop the whole batch
        body = {"error": {"code": "internal", "detail": f"{type(error).__name__}: {error}"}}
    return Outcome("result" in body, orjson.dumps({"file": Path(path).name, **body}).decode())


@contextmanager
def local_outcomes(files: Sequence[Path], options: CamberOptions, workers: int
                   ) -> Iterator[Iterator[Outcome]]:
    """The outcomes of ``files`` in completion order, computed by ``workers`` processes.

    The workers are forked on entry: they start with numpy and the core already imported
    (with BLAS pinned, if the caller pinned it before numpy loaded). Enter this before
    anything starts a thread (a progress bar does), which a fork would not carry over.
    """
    if not files:
        yield iter(())
        return
    # A few chunks per worker: one round trip per chunk, and the last ones still balance.
    chunk = min(_MAX_CHUNK, math.ceil(len(files) / (4 * workers)))
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        yield pool.imap_unordered(functools.partial(file_line, options=options),
                                  [str(path) for path in files], chunk)


class ResultFile:
    """The output JSON Lines file, appended to line by line, with counts and a progress bar
    on stderr."""

    def __init__(self, path: Path, total: int) -> None:
        self.results = self.errors = 0
        self._file = path.open("a", encoding="utf-8")
        self._bar = tqdm(total=total, unit="file", file=sys.stderr)

    def write(self, outcome: Outcome) -> None:
        """Append one file's line."""
        self._file.write(outcome.line + "\n")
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
        self._file.close()
