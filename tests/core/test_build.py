"""The compiled kernels are the sources' own: a module built from other sources is refused."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import camberline
from camberline import _kernels

SOURCES = Path(camberline.__file__).parent


def test_the_installed_kernels_are_built_from_these_sources() -> None:
    _kernels.check_kernels(_kernels.DIGEST, SOURCES)  # as the import did


def test_kernels_older_than_their_sources_are_refused(tmp_path: Path) -> None:
    if not (SOURCES / "_compiled.pyx").exists():
        pytest.skip("an installed wheel: no sources to edit")
    for source in [SOURCES / "_compiled.pyx", *SOURCES.glob("_*.pxi")]:
        shutil.copy(source, tmp_path)
    _kernels.check_kernels(_kernels.DIGEST, tmp_path)
    with (tmp_path / "_ridge.pxi").open("a") as edited:
        edited.write("# an edit not built yet\n")
    with pytest.raises(ImportError, match=r"older than their sources.*pip install -e"):
        _kernels.check_kernels(_kernels.DIGEST, tmp_path)
