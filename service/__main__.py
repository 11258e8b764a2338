"""``python -m camberline.service``: the HTTP server, as ``camber-service``."""

from __future__ import annotations

import sys


def main() -> None:
    """Run the HTTP server, or say which extra to install when the web stack is missing."""
    # The workers' fork server imports the core while this process imports the web stack,
    # as `camber batch` starts it: the two imports take about a second each.
    from .compute import start_fork_server, worker

    start_fork_server(worker.PRELOAD)
    try:
        from .api.server import main as serve
    except ImportError as error:  # a base install: the core and the command only
        missing = error.name or "a web library"
        sys.exit(f"camber-service: {missing} is not installed; the web service needs the "
                 "service extra: pip install 'camberline[service]'")
    serve()


if __name__ == "__main__":
    main()
