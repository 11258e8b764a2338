"""The examples in the docstrings of every module of the installed package, one test each.

They run against ``camberline`` as installed, module by module (pytest's own doctest
collection would import the source folders under their folder names instead).
"""

from __future__ import annotations

import doctest
import importlib
import io
import pkgutil

import pytest

import camberline
import camberline.service

# The service is walked apart: in an editable install its folder is not inside the core's.
MODULES = sorted({name for package in (camberline, camberline.service)
                  for _, name, _ in pkgutil.walk_packages(package.__path__,
                                                          f"{package.__name__}.")})


def _examples() -> list[doctest.DocTest]:
    finder = doctest.DocTestFinder()
    found = []
    for name in [camberline.__name__, camberline.service.__name__, *MODULES]:
        found.extend(test for test in finder.find(importlib.import_module(name))
                     if test.examples)
    return sorted(found, key=lambda test: test.name)


@pytest.mark.parametrize("test", _examples(), ids=lambda test: test.name)
def test_docstring_examples(test: doctest.DocTest) -> None:
    report = io.StringIO()
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    runner.run(test, out=report.write)
    assert not runner.failures, report.getvalue()
