"""The camber line service around ``core``, in three programs that share one answer.

- :mod:`service.api`: the HTTP service (FastAPI), ``camber-service``.
- :mod:`service.compute`: the compute pool and the task its workers run; no HTTP.
- :mod:`service.cli`: the ``camber`` command, without FastAPI or pydantic.

:mod:`service.answer` builds the JSON answer from the core's types and :mod:`service.problems`
every problem document, for all three.
"""
