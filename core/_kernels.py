"""The core's compiled kernels (:mod:`camberline._compiled`), checked against their sources
where the sources are at hand: what the stage modules import.

An editable install (``pip install -e .``) builds the compiled module beside its sources;
edited and not built again, it would run the old code. It is refused instead, with the
command that builds it. An installed wheel holds no sources: nothing to check.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from ._compiled import *  # noqa: F403 (every kernel the stages call, through this module)
from ._compiled import DIGEST

__all__ = ["check_kernels"]


def check_kernels(digest: str, folder: Path) -> None:
    """Refuse a compiled module built from other sources than those in ``folder``.

    Parameters
    ----------
    digest : str
        The module's :data:`camberline._compiled.DIGEST`: the SHA-256 of the sources
        (``_*.pxi`` in name order, then ``_compiled.pyx``) it was built from.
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
    main = folder / "_compiled.pyx"
    if not main.exists():
        return
    sources = [*sorted(folder.glob("_*.pxi")), main]
    found = hashlib.sha256(b"".join(path.read_bytes() for path in sources)).hexdigest()
    if found != digest:
        raise ImportError(
            f"camberline's compiled kernels are older than their sources in {folder}: "
            "build them again with `pip install -e .` (or `python setup.py build_ext "
            "--inplace`)", name="camberline._compiled")


check_kernels(DIGEST, Path(__file__).parent)
