"""schemathesis against the OpenAPI schema, with a valid admin token: no 500, and no answer outside the schema."""

import pytest

schemathesis = pytest.importorskip("schemathesis", reason="schemathesis is a test dependency: pip install -e '.[dev]'")
from hypothesis import HealthCheck, given, settings  # noqa: E402

from tests.conftest import fresh_database  # noqa: E402
from webapp.app import create_app  # noqa: E402
from webapp.settings import Settings  # noqa: E402

pytestmark = pytest.mark.store  # its store is the module's, not a test's `db_url`


@pytest.fixture(scope="module")
def fuzzed_app(tmp_path_factory):
    with fresh_database(tmp_path_factory.mktemp("schema")) as url:
        yield from _fuzzed(url)


def _fuzzed(url):
    from fastapi.testclient import TestClient
    from sqlmodel import Session

    from webapp.auth import accounts
    from webapp.demo import load_demo

    app = create_app(Settings(database_url=url))
    with TestClient(app), Session(app.state.engine) as s:
        load_demo(s)
        user = accounts.add_user(s, "fuzzer", "fuzzer-password", admin=True)
        token = accounts.create_token(s, "fuzz", user=user)
    yield app, token
    app.state.engine.dispose()


def test_the_api_keeps_its_schema(fuzzed_app):
    app, token = fuzzed_app
    schema = schemathesis.openapi.from_asgi("/openapi.json", app)
    failures = []
    for operation in schema.get_all_operations():
        op = operation.ok()
        strategy = op.as_strategy()

        @settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck), database=None)
        @given(case=strategy)
        def run(case):
            response = case.call(headers={"Authorization": f"Bearer {token}"})
            assert response.status_code < 500, f"{case.method} {case.formatted_path}: {response.status_code}"
            case.validate_response(
                response,
                checks=(
                    schemathesis.checks.not_a_server_error,
                    schemathesis.checks.status_code_conformance,
                    schemathesis.checks.response_schema_conformance,
                ),
            )

        try:
            run()
        except Exception as exc:  # noqa: BLE001  collect every operation's failure, then report them all
            failures.append(f"{op.method.upper()} {op.path}: {str(exc)[:400]}")
    assert failures == []


def test_every_json_answer_has_a_model_in_the_schema(fuzzed_app):
    app, _ = fuzzed_app
    schema = app.openapi()
    untyped = []
    for path, operations in schema["paths"].items():
        for method, op in operations.items():
            ok = next((v for k, v in op["responses"].items() if k.startswith("2")), {})
            answer = ok.get("content", {}).get("application/json")
            if answer is None:
                continue  # no body (204), or a page
            found = answer.get("schema", {})
            if found in ({}, {"type": "object"}, {"additionalProperties": True, "type": "object"}):
                untyped.append(f"{method.upper()} {path}")
    assert untyped == []
    assert "SocialModelPublic" in schema["components"]["schemas"]
    assert "BeliefsPublic" in schema["components"]["schemas"]
