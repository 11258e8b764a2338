"""The ``camber`` command."""

from .command import main

__all__ = ["main"]
