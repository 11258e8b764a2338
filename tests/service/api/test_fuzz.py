"""Property-based fuzzing of the HTTP contract against the app's own OpenAPI document.

Schemathesis generates requests that fit the schema and requests that break it, sends them to
the app in process (its ASGI transport runs the lifespan, so a real pool computes), and runs
every default check on each answer: no server error, a documented status, content type and
headers, a body that matches the documented schema, schema-violating input rejected with a
4xx, schema-valid input accepted. Three checks of our own sharpen what the schema cannot say.
"""

from __future__ import annotations

import json
from typing import Any

import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis import Case, CheckContext, Response

from camberline.service.api.app import create_app
from camberline.service.api.settings import Settings
from camberline.service.problems import PROBLEM_JSON

# Small limits keep every generated case quick: a valid outline is computed on at most 256
# cells, and anything slower still ends in a documented 504 after 2 s.
APP = create_app(Settings(workers=2, max_resolution=256, task_timeout_s=2.0, batch_limit=5))
MAX_EXAMPLES = 50

CONFIG = schemathesis.Config.from_dict({
    "generation": {"mode": "all", "max-examples": MAX_EXAMPLES},
    "checks": {
        # A schema-valid request may still be a section the pipeline refuses (422 with the
        # core's code) or exceed a configurable limit: expected, see schema_valid_is_not_...
        "positive_data_acceptance": {"expected-statuses": ["2xx", "422"]},
    },
    "operations": [{
        # A batch validates each item on its own and answers a bad one in its place (200):
        # see every_batch_item_is_answered.
        "include-path": "/v1/camber/batch",
        "checks": {"negative_data_rejection": {"enabled": False}},
    }],
})

# from_asgi() would fetch the document through the app, which starts its lifespan (the pool)
# at import, that is during collection; the document is the same, and the app attached below
# is reached in process all the same.
schema = schemathesis.openapi.from_dict(APP.openapi(), config=CONFIG)
schema.app = APP


def problem_status_matches(_: CheckContext, response: Response, case: Case) -> None:
    """Every error is a problem document whose ``status`` is the HTTP status."""
    if response.status_code >= 400:
        assert response.headers["content-type"] == [PROBLEM_JSON]
        body = json.loads(response.content)
        assert body["status"] == response.status_code
        assert body["type"] == f"urn:camberline:problem:{body['code']}"


def schema_valid_is_not_invalid_request(_: CheckContext, response: Response, case: Case) -> None:
    """The schema and the validation agree: what fits the schema is never ``invalid_request``."""
    assert case.meta is not None
    if case.meta.generation.mode.is_positive and response.status_code == 422:
        assert json.loads(response.content)["code"] != "invalid_request", response.content


def every_batch_item_is_answered(_: CheckContext, response: Response, case: Case) -> None:
    """A 200 batch answer has one outcome per item, each a result or an error."""
    if case.operation.path == "/v1/camber/batch" and response.status_code == 200:
        outcomes: list[dict[str, Any]] = json.loads(response.content)["items"]
        assert len(outcomes) == len(case.body["items"])
        assert all((o["result"] is None) != (o["error"] is None) for o in outcomes)


@schema.parametrize()
@settings(deadline=None, max_examples=MAX_EXAMPLES,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
def test_every_answer_follows_the_contract(case: Case) -> None:
    case.call_and_validate(additional_checks=[problem_status_matches,
                                              schema_valid_is_not_invalid_request,
                                              every_batch_item_is_answered])
