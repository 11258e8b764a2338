"""Service configuration, read from ``CAMBER_*`` environment variables."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from core import RESOLUTION_RANGE, STATIONS_RANGE

__all__ = ["Settings"]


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
    max_points: int = Field(20_000, ge=3, description="Most coordinates accepted per section.")
    max_resolution: int = Field(
        RESOLUTION_RANGE.hi, ge=1,
        description="Largest grid resolution (cells along the chord) a client may ask.",
    )
    task_timeout_s: float = Field(
        10.0, gt=0, description="Compute time limit per section; the worker is then replaced."
    )
    max_body_bytes: int = Field(2 * 1024 * 1024, ge=1, description="Largest request body.")
    batch_limit: int = Field(100, ge=1, description="Most items in one batch request.")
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

    @property
    def capacity(self) -> int:
        """Requests in flight at most: one running per worker plus the queue."""
        return self.workers + (2 * self.workers if self.queue is None else self.queue)
