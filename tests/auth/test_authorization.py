"""Rights gate, norms judge: an authorization matrix generated from the route table, CSRF, tokens, sessions."""

import re

import pytest
from fastapi.routing import APIRoute
from fastapi.testclient import TestClient
from sqlmodel import Session

from tests.helpers import SOCIETY_AGENTS, make_match
from webapp.auth import accounts
from webapp.web.security import UNSAFE

PASSWORD = "a-password-9"


@pytest.fixture
def society_match(client, app):
    """A match with the offensive formation, b5 left without a role (so a contract can be given), and a person (or
    machine) for each kind of role."""
    mid = make_match(client, SOCIETY_AGENTS, formation="offensive")["id"]
    assert client.delete(f"/api/matches/{mid}/contracts/b5").status_code == 204
    tokens = {}
    with Session(app.state.engine) as s:
        for name, agent in (("referee", "h1"), ("assistant", "h2"), ("operator", "h4"), ("teammember", "h5")):
            user = accounts.add_user(s, name, PASSWORD)
            accounts.link_agent(s, name, mid, agent)
            tokens[name] = accounts.create_token(s, f"{name}-token", user=user)
        tokens["coach"] = accounts.create_token(s, "coach-robot", match_id=mid, agent="b6")
        tokens["robot"] = accounts.create_token(s, "robot-b3", match_id=mid, agent="b3")
    message = client.post(
        f"/api/matches/{mid}/coach-messages", json={"team": "home", "text": "press left", "t": 1}
    ).json()["id"]
    return mid, tokens, message


def _as(app, token=None):
    return TestClient(app, headers={"Authorization": f"Bearer {token}"} if token else {})


def _event(t, actor, act, **args):
    return {"events": [{"t": t, "actor": actor, "act": act, "args": args}]}


# For every state-changing route: a request, who may make it, one principal of a wrong role, and the status the
# rightful principal's request answers (a success: a 404 or a 422 there would mean the case tests nothing).
CASES = {
    ("POST", "/api/matches"): (
        lambda mid: {"json": {"name": "x", "home_team": "A", "away_team": "B"}},
        "admin",
        "referee",
        201,
    ),
    ("POST", "/api/matches/{match_id}/agents"): (
        lambda mid: {"json": {"agents": [{"key": "o1"}]}},
        "admin",
        "operator",
        201,
    ),
    ("POST", "/api/matches/{match_id}/contracts"): (
        lambda mid: {"json": {"agent": "b5", "role": "defender"}},
        "admin",
        "referee",
        201,
    ),
    ("DELETE", "/api/matches/{match_id}/contracts/{agent}"): (
        lambda mid: {"path": {"agent": "b4"}},
        "admin",
        "referee",
        204,
    ),
    ("POST", "/api/matches/{match_id}/formation"): (
        lambda mid: {"json": {"formation": "defensive"}},
        "admin",
        "teammember",
        200,
    ),
    ("POST", "/api/matches/{match_id}/role-switches"): (
        lambda mid: {"json": {"t": 5, "swap": ["b2", "b3"], "decided_by": "coach"}},
        "coach",
        "referee",
        201,
    ),
    ("POST", "/api/matches/{match_id}/interaction-contracts"): (
        lambda mid: {"json": {"scene": "apply-penalty", "parties": [{"agent": "h1", "role": "h-ref"}]}},
        "admin",
        "assistant",
        201,
    ),
    ("POST", "/api/matches/{match_id}/links"): (
        lambda mid: {"json": {"user": "referee", "agent": "h1"}},
        "admin",
        "referee",
        201,
    ),
    ("POST", "/api/matches/{match_id}/events"): (
        lambda mid: {"json": _event(10, "h1", "decide-penalty", robot="b3", violation="Pushing")},
        "referee",
        "assistant",
        201,
    ),
    ("POST", "/api/matches/{match_id}/poses"): (
        lambda mid: {"json": {"poses": [{"agent": "b3", "t": 1, "x": 0, "y": 0, "theta": 0}]}},
        "robot",
        "coach",
        201,
    ),
    ("POST", "/matches"): (
        lambda mid: {"data": {"name": "x", "home_team": "A", "away_team": "B"}},
        "admin",
        "referee",
        303,
    ),
    ("POST", "/matches/{match_id}/setup/contract"): (
        lambda mid: {"data": {"agent": "b5", "role": "defender"}},
        "admin",
        "referee",
        303,
    ),
    ("POST", "/matches/{match_id}/setup/formation"): (
        lambda mid: {"data": {"formation": "defensive"}},
        "admin",
        "operator",
        303,
    ),
    ("POST", "/matches/{match_id}/setup/{action}"): (
        lambda mid: {"path": {"action": "status"}, "data": {"status": "live"}},
        "admin",
        "referee",
        303,
    ),
    ("PATCH", "/api/matches/{match_id}"): (lambda mid: {"json": {"status": "live"}}, "admin", "operator", 200),
    ("POST", "/matches/{match_id}/console"): (
        lambda mid: {
            "data": {
                "agent": "h2",
                "act": "apply-penalty",
                "arg_robot": "b3",
                "arg_penalty": "standardRemovalPenalty",
            }
        },
        "assistant",
        "coach",
        303,
    ),
    ("POST", "/api/matches/{match_id}/coach-messages"): (
        lambda mid: {"json": {"team": "home", "text": "go left", "t": 20}},
        "coach",
        "referee",
        201,
    ),
    ("POST", "/api/matches/{match_id}/coach-messages/{message_id}/forward"): (
        lambda mid: {"json": {"t": 3}},
        "operator",
        "coach",
        200,
    ),
    ("POST", "/api/matches/{match_id}/coach-messages/{message_id}/drop"): (
        lambda mid: {"json": {"reason": "no", "t": 3}},
        "operator",
        "referee",
        200,
    ),
    ("POST", "/matches/{match_id}/coach-queue/{message_id}"): (
        lambda mid: {"data": {"decision": "drop", "reason": "no"}},
        "operator",
        "coach",
        303,
    ),
    ("POST", "/matches/{match_id}/coach"): (lambda mid: {"data": {"text": "go right"}}, "coach", "referee", 303),
    ("POST", "/logout"): None,  # needs only a session (and its CSRF token): tested below
    ("POST", "/login"): None,  # public by design: tested below
}


def _routes(app):
    """(method, path) of every state-changing route, included routers and all."""
    found = set()
    for route in app.routes:
        contexts = [route] if isinstance(route, APIRoute) else list(getattr(route, "effective_route_contexts", list)())
        for c in contexts:
            found |= {(m, c.path) for m in (c.methods or ()) if m in UNSAFE}
    assert found, "no state-changing route found: the route table changed shape"
    return sorted(found)


def test_every_state_changing_route_has_a_case(app):
    assert set(_routes(app)) == set(CASES)


@pytest.mark.parametrize("route", [k for k, v in CASES.items() if v is not None], ids=lambda r: f"{r[0]} {r[1]}")
def test_authorization_matrix(app, client, admin_token, society_match, route):
    mid, tokens, message = society_match
    tokens = {**tokens, "admin": admin_token}
    method, template = route
    make, allowed, wrong, status = CASES[route]
    spec = make(mid)
    path = template.replace("{match_id}", str(mid)).replace("{message_id}", str(message))
    for k, v in spec.get("path", {}).items():
        path = path.replace("{" + k + "}", v)
    kwargs = {k: v for k, v in spec.items() if k in ("json", "data")}

    with _as(app) as anon:
        r = anon.request(method, path, follow_redirects=False, **kwargs)
        assert r.status_code in (401, 303), f"anonymous {method} {path}: {r.status_code}"
        if r.status_code == 303:
            assert r.headers["location"].startswith("/login")
    with _as(app, tokens[wrong]) as c:
        r = c.request(method, path, follow_redirects=False, **kwargs)
        assert r.status_code == 403, f"{wrong} {method} {path}: {r.status_code} {r.text[:200]}"
    with _as(app, tokens[allowed]) as c:
        r = c.request(method, path, follow_redirects=False, **kwargs)
        assert r.status_code == status, f"{allowed} {method} {path}: {r.status_code} {r.text[:300]}"


def test_the_missing_right_is_named(app, society_match):
    mid, tokens, _message = society_match
    with _as(app, tokens["assistant"]) as c:
        r = c.post(
            f"/api/matches/{mid}/events", json=_event(10, "h2", "decide-penalty", robot="b3", violation="Pushing")
        )
    assert r.status_code == 403
    msg = r.json()["detail"][0]["msg"]
    assert "h2 enacts a-ref, which lacks the right decide-penalty" in msg and "h-ref" in msg
    with _as(app, tokens["assistant"]) as c:
        r = c.post(
            f"/api/matches/{mid}/events", json=_event(10, "h1", "decide-penalty", robot="b3", violation="Pushing")
        )
    assert r.status_code == 403 and "acts as h2, not as h1" in r.json()["detail"][0]["msg"]


def test_an_authorised_act_that_breaks_a_norm_is_stored_and_judged(app, client, society_match):
    mid, tokens, _message = society_match
    with _as(app, tokens["coach"]) as c:
        r = c.post(f"/api/matches/{mid}/events", json=_event(20, "b6", "communicate", receiver="b3", channel="direct"))
    assert r.status_code == 201  # the coach may communicate; the norm forbids it directly to a robot
    violations = client.get(f"/api/matches/{mid}/state").json()["violations"]
    assert [v["norm"] for v in violations] == ["coach.norms[2]"]


def _login(c: TestClient, name: str, password: str):
    page = c.get("/login")
    token = re.search(r'name="csrf_token" value="([^"]+)"', page.text).group(1)
    return c.post(
        "/login",
        data={"username": name, "password": password, "csrf_token": token, "next": "/matches"},
        follow_redirects=False,
    )


def test_csrf_is_required_for_session_writes(app, society_match, admin_token):
    from tests.conftest import ADMIN_PASSWORD

    with _as(app) as c:
        assert _login(c, "admin", ADMIN_PASSWORD).status_code == 303
        page = c.get("/matches").text
        csrf = re.search(r'"X-CSRF-Token": "([^"]+)"', page).group(1)
        form = {"name": "Final", "home_team": "A", "away_team": "B"}
        missing = c.post("/matches", data=form, follow_redirects=False)
        assert missing.status_code == 403 and "CSRF token is missing" in missing.text
        wrong = c.post("/matches", data={**form, "csrf_token": "nope"}, follow_redirects=False)
        assert wrong.status_code == 403 and "CSRF token is wrong" in wrong.text
        header = c.post("/api/matches", json=form, headers={"X-CSRF-Token": "nope"})
        assert header.status_code == 403
        ok = c.post("/matches", data={**form, "csrf_token": csrf}, follow_redirects=False)
        assert ok.status_code == 303
        assert c.post("/api/matches", json=form, headers={"X-CSRF-Token": csrf}).status_code == 201


def test_session_cookie_is_renewed_at_login_and_flags(app, admin_token):
    from tests.conftest import ADMIN_PASSWORD

    with _as(app) as c:
        first = _login(c, "admin", ADMIN_PASSWORD)
        cookie1 = c.cookies.get("touchline_session")
        assert (
            "httponly" in first.headers["set-cookie"].lower() and "samesite=lax" in first.headers["set-cookie"].lower()
        )
        _login(c, "admin", ADMIN_PASSWORD)
        cookie2 = c.cookies.get("touchline_session")
        assert cookie1 and cookie2 and cookie1 != cookie2
    with _as(app) as old:
        old.cookies.set("touchline_session", cookie1)
        assert old.get("/matches", follow_redirects=False).status_code == 303  # the session before the login is over
    with _as(app) as planted:
        planted.cookies.set("touchline_session", "made-up.value")
        assert planted.get("/api/matches").status_code == 401


def test_logout_ends_the_session(app, admin_token):
    from tests.conftest import ADMIN_PASSWORD

    with _as(app) as c:
        _login(c, "admin", ADMIN_PASSWORD)
        cookie = c.cookies.get("touchline_session")
        csrf = re.search(r'"X-CSRF-Token": "([^"]+)"', c.get("/matches").text).group(1)
        assert c.post("/logout", follow_redirects=False).status_code == 403  # no CSRF token
        assert c.post("/logout", data={"csrf_token": csrf}, follow_redirects=False).status_code == 303
    with _as(app) as again:
        again.cookies.set("touchline_session", cookie)
        assert again.get("/api/matches").status_code == 401


def test_revoked_tokens_stop_working(app, client, society_match):
    mid, tokens, _message = society_match
    with _as(app, tokens["robot"]) as c:
        assert c.get(f"/api/matches/{mid}").status_code == 200
    with Session(app.state.engine) as s:
        assert accounts.revoke_token(s, "robot-b3") == 1
    with _as(app, tokens["robot"]) as c:
        r = c.get(f"/api/matches/{mid}")
        assert r.status_code == 401 and "revoked" in r.json()["detail"]


def test_login_is_throttled(app, admin_token):
    with _as(app) as c:
        codes = [_login(c, "admin", "wrong-password").status_code for _ in range(6)]
        assert codes == [401] * 5 + [429]
        from tests.conftest import ADMIN_PASSWORD

        assert _login(c, "admin", ADMIN_PASSWORD).status_code == 429  # still paused


def test_security_headers(app, client):
    r = client.get("/matches")
    assert (
        "default-src 'self'" in r.headers["content-security-policy"]
        and "frame-ancestors 'none'" in r.headers["content-security-policy"]
    )
    assert r.headers["x-content-type-options"] == "nosniff" and r.headers["x-frame-options"] == "DENY"


def test_pages_and_api_need_a_login(anon):
    assert anon.get("/api/health").status_code == 200
    assert anon.get("/api/matches").status_code == 401
    r = anon.get("/matches", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/login?next=/matches&why=login"
    assert anon.get("/login").status_code == 200


def test_an_unexpected_error_answers_500_with_the_security_headers(settings, admin_token_for):
    from fastapi.testclient import TestClient

    from webapp.app import create_app

    app = create_app(settings)

    @app.get("/api/boom")
    def boom():
        raise RuntimeError("a bug")

    with TestClient(app, raise_server_exceptions=False) as c:
        r = c.get("/api/boom")
    assert r.status_code == 500
    assert r.headers["x-content-type-options"] == "nosniff" and r.headers["x-frame-options"] == "DENY"
    assert "default-src 'self'" in r.headers["content-security-policy"]


def test_a_store_busy_past_the_pool_timeout_answers_503_not_a_hang(settings, admin_token_for):
    """Every pooled connection held elsewhere: a request waits the pool's timeout in a worker thread, then 503."""
    from fastapi.testclient import TestClient

    from webapp.app import create_app

    app = create_app(settings.model_copy(update={"database_pool": 1, "database_pool_timeout": 0.3}))
    token = admin_token_for(app)
    with TestClient(app, headers={"Authorization": f"Bearer {token}"}) as c:
        held = app.state.engine.connect()  # the pool's one connection, taken
        try:
            r = c.get("/api/matches")
        finally:
            held.close()
        assert r.status_code == 503 and r.headers["retry-after"] == "2", r.text
        assert "busy" in r.json()["detail"]
        assert c.get("/api/matches").status_code == 200  # given back: served again


def _correction(t, actor, act, seq, **args):
    return {"events": [{"t": t, "actor": actor, "act": act, "args": args, "corrects_seq": seq}]}


def test_correcting_an_act_is_a_right_of_the_rule_set(app, client, society_match):
    """thesis.yaml `corrections`: an author within 30 s, the h-ref over the referees' acts, the GC-op over the
    GameController's; nobody else. The corrected act and the correction both stay in the log."""
    from webapp.monitor.legal import acts_of_roles

    mid, tokens, _message = society_match
    with _as(app, tokens["referee"]) as c:
        decided = c.post(
            f"/api/matches/{mid}/events", json=_event(10, "h1", "decide-penalty", robot="b3", violation="Pushing")
        )
    assert decided.status_code == 201, decided.text
    decided_seq = decided.json()["events"][0]["seq"]
    with _as(app, tokens["assistant"]) as c:
        applied = c.post(
            f"/api/matches/{mid}/events",
            json=_event(12, "h2", "apply-penalty", robot="b3", penalty="standardRemovalPenalty"),
        )
    applied_seq = applied.json()["events"][0]["seq"]

    # the team member may record acts of its own, but not erase the referee's decision with one
    own_act = sorted(acts_of_roles("thesis")["h-tm"])[0]
    with _as(app, tokens["teammember"]) as c:
        r = c.post(f"/api/matches/{mid}/events", json=_correction(20, "h5", own_act, decided_seq))
    assert r.status_code == 403, r.text
    problem = r.json()["detail"][0]
    assert problem["loc"][-1] == "corrects_seq" and "may not correct event" in problem["msg"]

    # the assistant corrects its own act within the window, not after it
    with _as(app, tokens["assistant"]) as c:
        late = c.post(
            f"/api/matches/{mid}/events",
            json=_correction(50, "h2", "apply-penalty", applied_seq, robot="b3", penalty="standardRemovalPenalty"),
        )
        assert late.status_code == 403 and "within 30 s" in late.json()["detail"][0]["msg"]
        soon = c.post(
            f"/api/matches/{mid}/events",
            json=_correction(30, "h2", "apply-penalty", applied_seq, robot="b4", penalty="standardRemovalPenalty"),
        )
        assert soon.status_code == 201, soon.text
    # the head referee corrects the assistant's act at any time, restating an act it has no right to itself
    with _as(app, tokens["referee"]) as c:
        r = c.post(
            f"/api/matches/{mid}/events",
            json=_correction(200, "h1", "apply-penalty", applied_seq, robot="b5", penalty="standardRemovalPenalty"),
        )
        assert r.status_code == 201, r.text
        # but a new act of that kind, correcting nothing, is still not its right
        r = c.post(
            f"/api/matches/{mid}/events",
            json=_event(210, "h1", "apply-penalty", robot="b5", penalty="standardRemovalPenalty"),
        )
        assert r.status_code == 403
    logged = client.get(f"/api/matches/{mid}/events").json()
    assert [(e["act"], e["corrects_seq"]) for e in logged if e["act"] == "apply-penalty"] == [
        ("apply-penalty", None),
        ("apply-penalty", applied_seq),
        ("apply-penalty", applied_seq),
    ]


def test_the_source_is_set_by_the_server(app, client, society_match):
    mid, _tokens, _message = society_match
    forged = _event(10, "h5", "decide-penalty", robot="b3", violation="Pushing")
    forged["events"][0]["source"] = "gamecontroller"
    before = client.get(f"/api/matches/{mid}/events").json()
    r = client.post(f"/api/matches/{mid}/events", json=forged)
    assert r.status_code == 422
    problem = r.json()["detail"][0]
    assert problem["loc"] == ["body", "events", 0, "source"] and "set by the server" in problem["msg"]
    assert client.get(f"/api/matches/{mid}/events").json() == before  # nothing stored
    r = client.post(
        f"/api/matches/{mid}/events", json=_event(10, "h1", "decide-penalty", robot="b3", violation="Pushing")
    )
    assert r.json()["events"][0]["source"] == "api"
