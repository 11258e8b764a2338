"""The compiled kernels checked against their sources, where the sources are at hand.

An editable install (``pip install -e .``) builds :mod:`camberline._kernels` beside its
sources; edited and not built again, the module would run the old code. Importing this
module (``camberline`` does, first) refuses it instead, with the command that builds it. An
installed wheel holds no sources: nothing to check.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from . import _kernels

__all__ = ["check_kernels"]


def check_kernels(digest: str, folder: Path) -> None:
    """Refuse a kernels module built from other sources than those in ``folder``.

    Parameters
    ----------
    digest : str
        The module's :data:`camberline._kernels.DIGEST`.
    folder : Path
        Where the sources would be.

    Raises
    ------
    ImportError
        The sources there hash otherwise: they changed since the module was built.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as empty:
    ...     check_kernels("anything", Path(empty))  # no sources: an installed wheel
    """
    main = folder / "_kernels.pyx"
    if not main.exists():
        return
    sources = [*sorted(folder.glob("_*.pxi")), main]
    found = hashlib.sha256(b"".join(path.read_bytes() for path in sources)).hexdigest()
    if found != digest:
        raise ImportError(
            f"camberline's compiled kernels are older than their sources in {folder}: "
            "build them again with `pip install -e .` (or `python setup.py build_ext "
            "--inplace`)", name="camberline._kernels")


check_kernels(_kernels.DIGEST, Path(__file__).parent)
