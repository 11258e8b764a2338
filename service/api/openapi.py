"""The OpenAPI document, with error responses under ``application/problem+json``.

Regenerate the committed copy with
``python -m camberline.service.api.openapi > openapi/openapi.json``.
"""

from __future__ import annotations

import json
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi

from ..problems import PROBLEM_JSON

__all__ = ["build_spec", "install_openapi", "main"]

MULTIPART = "multipart/form-data"


def build_spec(app: FastAPI) -> dict[str, Any]:
    """``app``'s OpenAPI document."""
    spec = get_openapi(title=app.title, version=app.version, description=app.description,
                       routes=app.routes)
    # FastAPI files every declared response model under application/json.
    for operations in spec["paths"].values():
        for operation in operations.values():
            for status, response in operation.get("responses", {}).items():
                content = response.get("content", {})
                if int(status) >= 400 and "application/json" in content:
                    response["content"] = {PROBLEM_JSON: content["application/json"]}
            form = operation.get("requestBody", {}).get("content", {}).get(MULTIPART)
            if form is not None:
                _declare_json_parts(form, spec["components"]["schemas"])
    return spec


def _declare_json_parts(form: dict[str, Any], schemas: dict[str, Any]) -> None:
    """Describe ``Json[Model]`` form fields as JSON parts of a ``multipart/form-data`` body.

    FastAPI gives such a field ``{"type": "string", "contentSchema": Model}``; in JSON Schema
    2020-12 ``contentSchema`` is an annotation that validators and generators ignore, so any
    string would fit. OpenAPI's own description of a JSON part is the model's schema itself
    with an ``encoding`` of ``application/json``, which is also what clients then send.
    """
    schema = form["schema"]
    body = schemas[schema["$ref"].rsplit("/", 1)[1]] if "$ref" in schema else schema
    for name, field in body["properties"].items():
        if field.get("contentMediaType") == "application/json" and "contentSchema" in field:
            extra = {k: v for k, v in field.items()
                     if k not in ("type", "contentMediaType", "contentSchema")}
            body["properties"][name] = {**field["contentSchema"], **extra}
            form.setdefault("encoding", {})[name] = {"contentType": "application/json"}


def install_openapi(app: FastAPI) -> None:
    """Serve :func:`build_spec` at ``/openapi.json`` (built once, on first request)."""

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = build_spec(app)
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]


def main() -> None:
    """Print the default app's OpenAPI document."""
    from .app import create_app  # here: the app module itself imports this one

    print(json.dumps(create_app().openapi(), indent=2, ensure_ascii=False))


if __name__ == "__main__":
    main()
