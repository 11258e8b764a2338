"""What every test shares: Hypothesis draws the same examples on every run (a property test
that fails, fails again; one that passes does not pass by luck of the seed), and the core's
compiled kernels are ready before the first test, which would otherwise time their compiling
(seconds on a cold cache) as its own."""

from hypothesis import settings

import service.compute.warm  # noqa: F401

settings.register_profile("derandomized", derandomize=True)
settings.load_profile("derandomized")
