"""``camber-service``: run the HTTP server."""

from __future__ import annotations

import argparse
import gc
from collections.abc import Sequence

import uvicorn
from pydantic import ValidationError

from .app import create_app
from .protocol import ConnectionLimits, guarded_protocol
from .routes import PROBE_PATHS
from .settings import Settings

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> None:
    """Serve the app with uvicorn; flags override ``CAMBER_*`` environment variables."""
    parser = argparse.ArgumentParser(
        prog="camber-service", description="Mean camber line extraction over HTTP."
    )
    parser.add_argument("--host", help="interface to bind (default 127.0.0.1)")
    parser.add_argument("--port", type=int, help="TCP port (default 8000)")
    parser.add_argument("--workers", type=int, help="compute processes (default 2)")
    args = parser.parse_args(argv)
    try:
        settings = Settings(**{k: v for k, v in vars(args).items() if v is not None})
    except ValidationError as error:  # told by flag or variable, not pydantic's report
        flags = {name for name, value in vars(args).items() if value is not None}
        parser.error("; ".join(
            f"{_setting(str(found['loc'][0]) if found['loc'] else '', flags)}: {found['msg']}"
            for found in error.errors()))
    app = create_app(settings)
    # The ~90k objects of the imported libraries and the app live as long as the process: a
    # full collection that scans them pauses the event loop for 50-100 ms under load, every
    # /healthz included. Frozen, they are left out of every collection from now on.
    gc.freeze()
    limits = ConnectionLimits(head_bytes=settings.max_header_bytes,
                              header_timeout_s=settings.header_timeout_s,
                              body_timeout_s=settings.body_timeout_s,
                              max_connections=settings.max_connections,
                              probe_paths=PROBE_PATHS)
    # One server process: the parallelism is the compute pool, sized by --workers. Its
    # HTTP/1.1 is uvicorn's httptools protocol with the limits uvicorn lacks (.protocol).
    uvicorn.run(app, host=settings.host, port=settings.port, access_log=settings.access_log,
                http=guarded_protocol(limits, app.state.metrics.connection_refused),
                ws="none", timeout_keep_alive=settings.keep_alive_timeout_s)


def _setting(name: str, flags: set[str]) -> str:
    """How a setting was given: its flag, or its ``CAMBER_*`` environment variable."""
    return f"--{name.replace('_', '-')}" if name in flags else f"CAMBER_{name.upper()}"


if __name__ == "__main__":
    main()
