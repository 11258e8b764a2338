"""Ground-truth generators (analytic sections, blades, wings) shared by tests and benchmarks.

Not a test module and not shipped with the library.
"""
