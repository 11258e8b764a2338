"""Service configuration, read from ``CAMBER_*`` environment variables."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from camberline import RESOLUTION_RANGE, STATIONS_RANGE

from ..compute.cost import REFERENCE, Budget
from ..compute.surface import SurfaceLimits

__all__ = ["BATCH_LIMIT_MAX", "POINTS_LIMIT_MAX", "Settings"]

BATCH_LIMIT_MAX = 1000
"""Items in one batch at most, whatever the settings: the contract's bound, checked before any
item is validated."""
POINTS_LIMIT_MAX = 100_000
"""Points in one section at most, whatever the settings: the contract's bound, checked before
any point is."""


class Settings(BaseSettings):
    """Every knob of the service; ``CAMBER_<NAME>`` in the environment overrides the default.

    ``CAMBER_CORS_ORIGINS`` takes a comma-separated list (``https://a.example,https://b.example``).
    """

    model_config = SettingsConfigDict(env_prefix="CAMBER_", frozen=True)

    host: str = Field("127.0.0.1", description="Interface the HTTP server binds.")
    port: int = Field(8000, ge=0, le=65535, description="TCP port of the HTTP server.")
    workers: int = Field(2, ge=1, description="Compute processes in the pool.")
    queue: int | None = Field(
        None, ge=0,
        description="Requests admitted beyond one per worker, waiting for a free worker; "
        "default 2 x workers. Past workers + queue the service answers 503 at once.",
    )
    max_points: int = Field(20_000, ge=3, le=POINTS_LIMIT_MAX,
                            description="Most coordinates accepted per section.")
    max_resolution: int = Field(
        RESOLUTION_RANGE.hi, ge=1,
        description="Largest grid resolution (cells along the chord) a client may ask.",
    )
    task_timeout_s: float = Field(
        10.0, gt=0, description="Compute time limit per section; the worker is then replaced."
    )
    max_grid_cells: int = Field(
        4_000_000, ge=1,
        description="Most grid cells a computation may use: a worker holds about 85 bytes per "
        "cell (4,000,000 cells: 340 MB). A request past it is refused with too_costly.",
    )
    cost_scale: float = Field(
        1.0, ge=0,
        description="This machine's compute time over the reference machine's, by which the "
        "cost model's estimates are multiplied (bench/cost.py prints it); a request estimated "
        "past a third of task_timeout_s is refused with too_costly. 0 admits every request.",
    )
    max_body_bytes: int = Field(2 * 1024 * 1024, ge=1, description="Largest request body.")
    body_timeout_s: float = Field(
        30.0, gt=0, description="Longest time to receive a request's body, from its last "
        "header; past it the service answers 408 body_timeout and closes the connection.",
    )
    max_header_bytes: int = Field(
        64 * 1024, ge=1024, description="Largest request line and headers of one request; past "
        "it the service answers 431 headers_too_large and closes the connection, nothing more "
        "of it read.",
    )
    header_timeout_s: float = Field(
        10.0, gt=0, description="Longest time to receive a request's line and headers, from "
        "the connection's opening or the request's first byte; past it the service answers "
        "408 header_timeout (or closes a connection that sent nothing).",
    )
    keep_alive_timeout_s: float = Field(
        5.0, gt=0, description="How long an idle kept-alive connection stays open.",
    )
    max_connections: int = Field(
        1000, ge=1, description="Most connections open at once; past it a new one is answered "
        "503 too_many_connections and closed, but for a reserve of a few where a probe "
        "(/healthz, /readyz) is still answered, once per connection.",
    )
    batch_limit: int = Field(100, ge=1, le=BATCH_LIMIT_MAX,
                             description="Most items in one batch request.")
    max_mesh_bytes: int = Field(
        32 * 1024 * 1024, ge=1,
        description="Largest request body of POST /v1/camber/surface (a mesh file, or "
        "sections as JSON), instead of max_body_bytes.",
    )
    max_triangles: int = Field(1_000_000, ge=1, description="Most triangles of a mesh.")
    max_stations: int = Field(
        200, ge=1, le=STATIONS_RANGE.hi, description="Most span stations of one surface."
    )
    cors_origins: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="Origins allowed by CORS; empty disables CORS."
    )
    access_log: bool = Field(
        False, description="Log every request (uvicorn's access log); off by default: at "
        "hundreds of requests per second the one server process pays for each line."
    )

    @field_validator("cors_origins", mode="before")
    @classmethod
    def _split_origins(cls, value: object) -> object:
        # A plain comma-separated string is friendlier in an env file than a JSON list.
        if isinstance(value, str):
            return [origin.strip() for origin in value.split(",") if origin.strip()]
        return value

    def limits(self) -> SurfaceLimits:
        """What a computation may take under these settings: a section's limits, and a
        surface's besides."""
        admit_all = self.cost_scale == 0
        return SurfaceLimits(max_points=self.max_points, max_resolution=self.max_resolution,
                             max_stations=self.max_stations, max_triangles=self.max_triangles,
                             budget=None if admit_all else Budget(self.task_timeout_s,
                                                                  self.max_grid_cells),
                             cost=REFERENCE.scaled(self.cost_scale))

    @property
    def capacity(self) -> int:
        """Requests in flight at most: one running per worker plus the queue."""
        return self.workers + (2 * self.workers if self.queue is None else self.queue)
