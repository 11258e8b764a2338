"""Running an installed camberline as a stranger would: an unprivileged user, a read-only venv,
no home directory, a working directory it cannot write; for the wheel test and
``bench/startup.py``.

When this process is root the stranger is ``nobody`` (uid 65534), as a container's user is
someone other than whoever installed the image; otherwise it is the current user, whom the
read-only permissions bind all the same. A venv the stranger runs must be made by a Python
the stranger can run: one under root's home (pyenv's, say, with ``/root`` at mode 0700) will
not do, Debian's ``/usr/bin/python3.11`` will.
"""

from __future__ import annotations

import os
import shutil
import stat
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["NOBODY", "SYSTEM_PATH", "as_stranger", "make_read_only", "make_writable",
           "remove_tree", "stranger_env", "stranger_python", "workspace"]

NOBODY = 65534
"""The uid and gid of ``nobody``, the stranger when this process is root."""
SYSTEM_PATH = "/usr/local/bin:/usr/bin:/bin"
"""Where a system Python is looked for, and the stranger's PATH after the venv's scripts."""


def as_stranger() -> dict[str, Any]:
    """Keyword arguments of :mod:`subprocess` that run a command as the stranger."""
    if os.geteuid() != 0:
        return {}
    return {"user": NOBODY, "group": NOBODY, "extra_groups": []}


def stranger_env(venv: Path, home: Path, **extra: str) -> dict[str, str]:
    """A minimal environment: the venv's scripts first on PATH, HOME at ``home`` (which should
    not exist), and nothing of this process's own (no PYTHONPATH, no VIRTUAL_ENV)."""
    return {"PATH": f"{venv / 'bin'}:{SYSTEM_PATH}", "HOME": str(home), "LANG": "C.UTF-8",
            **extra}


def stranger_python(version: tuple[int, int] | None = None) -> str | None:
    """A Python of ``version`` (default this one's major and minor) that the stranger can run
    and that can make a venv; None if there is none.

    Tried in turn: this interpreter's base (its venv's), then ``python3.X`` and ``python3`` on
    :data:`SYSTEM_PATH`.
    """
    wanted = version or sys.version_info[:2]
    name = "python{}.{}".format(*wanted)
    candidates = [getattr(sys, "_base_executable", sys.executable),
                  shutil.which(name, path=SYSTEM_PATH), shutil.which("python3", path=SYSTEM_PATH)]
    probe = "import sys, venv; print(*sys.version_info[:2])"
    home = Path(tempfile.gettempdir()) / "camber-no-home"
    for candidate in dict.fromkeys(c for c in candidates if c):
        try:
            run = subprocess.run([candidate, "-c", probe], capture_output=True, text=True,
                                 timeout=60, check=False, cwd="/",
                                 env={"PATH": SYSTEM_PATH, "HOME": str(home)}, **as_stranger())
        except (OSError, subprocess.SubprocessError):
            continue  # not executable by the stranger (a parent directory at 0700, say)
        if run.returncode == 0 and run.stdout.split() == [str(part) for part in wanted]:
            return candidate
    return None


def make_read_only(root: Path) -> None:
    """``chmod -R a-w root`` (symbolic links left alone: their mode means nothing)."""
    for dirpath, dirnames, filenames in os.walk(root, topdown=False):
        for name in [*dirnames, *filenames]:
            _chmod(Path(dirpath, name), clear=0o222)
    _chmod(root, clear=0o222)


def make_writable(root: Path) -> None:
    """Give the owner back write access to every directory under ``root`` (files need none
    to be removed)."""
    _chmod(root, add=stat.S_IWUSR)
    for dirpath, dirnames, _ in os.walk(root):
        for name in dirnames:
            _chmod(Path(dirpath, name), add=stat.S_IWUSR)


def remove_tree(root: Path) -> None:
    """Remove ``root`` even if made read-only (root may ignore the modes; others may not)."""
    if root.exists():
        make_writable(root)
        shutil.rmtree(root)


@contextmanager
def workspace(prefix: str) -> Iterator[Path]:
    """A new temporary directory the stranger can enter (``mkdtemp`` makes it 0700), removed
    with everything in it afterwards, read-only or not."""
    root = Path(tempfile.mkdtemp(prefix=prefix))
    try:
        root.chmod(0o755)
        yield root
    finally:
        remove_tree(root)


def _chmod(path: Path, clear: int = 0, add: int = 0) -> None:
    mode = path.lstat().st_mode
    if not stat.S_ISLNK(mode):
        path.chmod((stat.S_IMODE(mode) & ~clear) | add)
