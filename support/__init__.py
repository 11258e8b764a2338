"""Support shared by the tests and the benchmarks: ground truth, generated sections, servers.

Not a test module and not shipped with the package; importable from a checkout's root.
"""
