"""The compiled kernels: one Cython extension, ``camberline._compiled``, built with the
package (``pyproject.toml`` describes the rest)."""

import hashlib
from pathlib import Path

from Cython.Build import cythonize
from setuptools import Extension, setup

DIRECTIVES = {"language_level": 3, "boundscheck": False, "wraparound": False,
              "cdivision": True, "initializedcheck": False}
# -O2 and no debug information: half the compiling time of Python's own -g -O3. No -march:
# the code runs on any x86-64 machine, as a wheel or an image must.
FLAGS = ["-O2", "-g0"]
SOURCES = [*sorted(Path("core").glob("_*.pxi")), Path("core/_compiled.pyx")]
# The module knows what it was built from: a source tree whose kernels changed since refuses
# to import it (camberline._kernels) instead of running old code.
DIGEST = hashlib.sha256(b"".join(path.read_bytes() for path in SOURCES)).hexdigest()

setup(ext_modules=cythonize(
    [Extension("camberline._compiled", ["core/_compiled.pyx"], extra_compile_args=FLAGS,
               define_macros=[("KERNELS_DIGEST", f'"{DIGEST}"')])],
    compiler_directives=DIRECTIVES))
