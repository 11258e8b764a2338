"""The camber line service around the core, in three programs that share one answer.

- :mod:`camberline.service.api`: the HTTP service (FastAPI), ``camber-service``.
- :mod:`camberline.service.compute`: the compute pool and the task its workers run; no HTTP.
- :mod:`camberline.service.cli`: the ``camber`` command, without FastAPI or pydantic.

:mod:`camberline.service.answer` builds the JSON answer from the core's types and
:mod:`camberline.service.problems` every problem document, for all three.
"""
