"""What every test shares: Hypothesis draws the same examples on every run (a property test
that fails, fails again; one that passes does not pass by luck of the seed)."""

from hypothesis import settings

settings.register_profile("derandomized", derandomize=True)
settings.load_profile("derandomized")
