"""Paths that take a JSON body or the same request as ``multipart/form-data`` files: the route
class that sends each body to its reader, the form's OpenAPI body, and the form read into its
model with the field errors a JSON body gets."""

from __future__ import annotations

from collections.abc import Awaitable, Callable, Coroutine, Sequence
from typing import Any, TypeVar

from fastapi import Request, Response
from pydantic import BaseModel, ValidationError
from starlette.datastructures import UploadFile
from starlette.exceptions import HTTPException

from .json_route import JSONRoute, accepts, body_error
from .openapi import MULTIPART
from .routes import refuse_repeated

__all__ = ["multipart_body", "multipart_route", "read_form"]

Upload = TypeVar("Upload", bound=BaseModel)


def multipart_body(model: type[BaseModel]) -> dict[str, Any]:
    """The ``openapi_extra`` of a path that also takes ``model`` as a form: its schema, the
    models it uses referred to where the JSON body puts them."""
    schema = model.model_json_schema(ref_template="#/components/schemas/{model}")
    schema.pop("$defs", None)
    return {"requestBody": {"content": {MULTIPART: {"schema": schema}}}}


def multipart_route(upload: Callable[[Request], Awaitable[Response]]) -> type[JSONRoute]:
    """A route class whose multipart bodies go to ``upload``, JSON ones to the endpoint."""

    class MultipartRoute(JSONRoute):
        def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
            handler = super().get_route_handler()

            async def route_handler(request: Request) -> Response:
                if accepts(MULTIPART, request.headers.get("content-type")):
                    return await upload(request)
                return await handler(request)

            return route_handler

    return MultipartRoute


async def read_form(request: Request, model: type[Upload], files: Sequence[str]
                    ) -> tuple[Upload, dict[str, str | None]]:
    """The request's form as ``model`` (its ``files`` parts read, its other fields as they
    came), and each file part's file name (None for a part sent as a text field).

    Raises
    ------
    HTTPException
        400: the form cannot be parsed (as FastAPI answers it).
    RequestValidationError, InvalidRequestError
        The fields do not match ``model``, or a part is repeated.
    """
    names: dict[str, str | None] = {}
    try:
        # Closes the form's spooled files on the way out.
        async with request.form() as form:
            fields: dict[str, Any] = {key: form[key] for key in model.model_fields
                                      if key not in files and key in form}
            for name in files:
                part = form.get(name)
                if isinstance(part, UploadFile):
                    fields[name], names[name] = await part.read(), part.filename
                elif part is not None:
                    fields[name], names[name] = part, None
    except Exception as error:  # a broken form, answered as FastAPI answers one
        raise HTTPException(400, "There was an error parsing the body") from error
    try:
        upload = model.model_validate(fields)
    except ValidationError as error:
        raise body_error(error) from None
    refuse_repeated(form, model.model_fields)  # as /v1/camber/file, after the fields
    return upload, names
