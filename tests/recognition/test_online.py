"""Recognition in the product: stored models, beliefs at a match time, the coach's suggestion."""

import html
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sqlmodel import Session

from webapp.coach import checks
from webapp.demo import load_demo, load_real_match
from webapp.society.spec import load_society


@pytest.fixture
def demo(client, app):
    with Session(app.state.engine) as s:
        match, _ = load_demo(s)
    return match.id


def test_every_tactic_passes_the_message_checks_by_construction():
    for rule_set in ("thesis", "spl-2014"):
        society = load_society(rule_set)
        assert society.tactics
        for tactic in society.tactics:
            found = checks.check_message(society, tactic.message, 100.0, None)
            assert checks.passed(found), (tactic, [c for c in found if not c.verdict])


def test_beliefs_follow_the_poses(client, demo):
    early = client.get(f"/api/matches/{demo}/beliefs?t=60").json()
    assert early["model"]["name"].startswith("demo")
    robots = early["robots"]
    assert {"b1", "b2", "b3", "b4", "b5"} <= set(robots)
    for b in robots.values():
        assert b["behaviour"] in ("GoToOwnGoal", "GoToOppGoal", "undecided")
        assert sum(b["beliefs"].values()) == pytest.approx(1, abs=0.01) and 0 <= b["confidence"] <= 1
    assert robots["b1"]["role"] == "goalkeeper"
    assert early["role_model"]["name"].startswith("demo role")
    recognised = {a: b["recognised_role"] for a, b in robots.items() if b["recognised_role"]}
    assert recognised, "the role model answers for robots with 10 s of poses"
    for r in recognised.values():
        assert r["role"] in ("goalkeeper", "field-player", "undecided") and 0 <= r["confidence"] <= 1
        assert sum(r["beliefs"].values()) == pytest.approx(1, abs=0.01)
    later = client.get(f"/api/matches/{demo}/beliefs?t=150").json()["robots"]
    assert later != robots  # the robots moved on
    assert early["suggestion"]["message"] in {t.message for t in load_society().tactics}


def test_the_real_keepers_are_found_and_parked_substitutes_have_no_role(client, demo, app):
    """On the real first half the role model names each team's keeper; B-Human's two substitutes, parked fallen
    beside the field all half, are in no role and count as no one's team-mate."""
    with Session(app.state.engine) as s:
        real, _ = load_real_match(s)
    robots = client.get(f"/api/matches/{real.id}/beliefs?t=300").json()["robots"]
    recognised = {a: b["recognised_role"]["role"] for a, b in robots.items() if b["recognised_role"]}
    assert recognised["b1"] == recognised["o1"] == "goalkeeper"
    assert {a for a, r in recognised.items() if r == "goalkeeper"} == {"b1", "o1"}
    assert not {"b8", "b9"} & set(recognised)
    assert {"b2", "b3", "o2", "o3"} <= set(recognised)
    assert not {"b8", "b9"} & set(robots)  # nor a behaviour: a robot down all the time it is read goes nowhere


def test_in_a_stoppage_roles_are_those_of_the_minute_before_play_stopped(client, demo, app):
    """The real half ends in ready (from 578.4 s), the robots walking to their kick-off places, and the coach's page
    opens it at its end (594.0 s), after a 6-s gap in the messages. Roles are read from the minute of play up to
    578.4 s, the same at every moment of the stoppage, and each team's keeper is its jersey 1."""
    with Session(app.state.engine) as s:
        real, _ = load_real_match(s)

    def recognised(t: float | None) -> dict:
        query = "" if t is None else f"?t={t}"
        robots = client.get(f"/api/matches/{real.id}/beliefs{query}").json()["robots"]
        return {a: b["recognised_role"] for a, b in robots.items() if b["recognised_role"]}

    end = recognised(None)
    assert client.get(f"/api/matches/{real.id}/beliefs").json()["roles_until"] == pytest.approx(578.4, abs=0.5)
    page = client.get(f"/matches/{real.id}/coach").text
    assert 'id="roles-until"' in page and "Play stopped at 9:38" in page
    assert {a for a, r in end.items() if r["role"] == "goalkeeper"} == {"b1", "o1"}
    assert {"b2", "b3", "b4", "b5", "b6", "b7", "o2", "o3", "o6", "o7"} <= set(end)
    stopped = client.get(f"/api/matches/{real.id}/poses?t0=578&t1=579&limit=1000").json()
    last_play = max(p["t"] for p in stopped if p["playing"])
    for t in (last_play, 582.0):  # at the last pose in play, and in ready
        then = recognised(t)
        assert {"b1", "o1"} <= set(then) and then == {a: r for a, r in end.items() if a in then}, t
    during_play = client.get(f"/api/matches/{real.id}/beliefs?t=500").json()
    assert (
        during_play["roles_until"] is None and "roles-until" not in client.get(f"/matches/{real.id}/coach?t=500").text
    )


def test_the_scripted_demo_keepers_are_recognised_all_match(client, demo):
    """The scripted demo's robots play their contracts: whenever the role model answers during play, each team's
    one goalkeeper is its jersey 1, the keeper the society contracts (a newcomer sees the roles agree)."""
    for t in range(50, 180, 8):
        robots = client.get(f"/api/matches/{demo}/beliefs?t={t}").json()["robots"]
        assert all(b["recognised_role"] is not None for b in robots.values()), t  # the model answers at every time
        keepers = {a for a, b in robots.items() if b["recognised_role"]["role"] == "goalkeeper"}
        assert keepers == {"b1", "o1"}, (t, keepers)
        assert robots["b1"]["role"] == "goalkeeper"


def test_no_model_is_a_clear_409(client, match):
    r = client.get(f"/api/matches/{match['id']}/beliefs")
    assert r.status_code == 409 and "recognition train" in r.json()["detail"][0]["msg"]


def test_the_coach_page_shows_behaviours_and_sends_the_suggestion(client, demo):
    """The page offers the tactic library's suggestion as a form; sending it queues that very text for the GC-op."""
    page = client.get(f"/matches/{demo}/coach").text
    assert 'id="recognised"' in page and 'id="suggestion"' in page
    assert "Recognised role" in page and 'class="recognised-role"' in page
    form = page[page.index('id="suggestion"') :]
    text = html.unescape(re.search(r'name="text" value="([^"]*)"', form).group(1))
    assert text
    before = {m["id"] for m in client.get(f"/api/matches/{demo}/coach-messages").json()}
    sent = client.post(f"/matches/{demo}/coach", data={"text": text}, follow_redirects=False)
    assert sent.status_code == 303, sent.text[:300]
    (queued,) = [m for m in client.get(f"/api/matches/{demo}/coach-messages").json() if m["id"] not in before]
    assert queued["text"] == text and queued["status"] == "pending"


@pytest.mark.parametrize("htmx", [False, True])
def test_the_coach_page_reviews_the_players_at_a_time(client, demo, htmx_headers, htmx):
    """?t= shows the players as recognised then (the beliefs the API gives for that time); the suggestion of then is
    told, not offered to send, as a message goes at now."""
    headers = htmx_headers if htmx else {}
    r = client.get(f"/matches/{demo}/coach?t=100", headers=headers)
    assert r.status_code == 200 and ("<html" in r.text) is (not htmx)
    assert "recognises them at 1:40.00" in r.text and 'id="suggestion-then"' in r.text
    assert 'id="suggestion"' not in r.text and "back to now (3:00.00)" in r.text
    then = client.get(f"/api/matches/{demo}/beliefs?t=100").json()
    assert then["suggestion"]["message"] in r.text
    for agent, b in then["robots"].items():
        if agent.startswith("b"):
            assert f"<code>{agent}</code>" in r.text and b["behaviour"] in r.text
    assert f'hx-get="/matches/{demo}/coach?t=100.0"' in r.text  # the live refresh keeps the time reviewed
    now = client.get(f"/matches/{demo}/coach", headers=headers).text
    assert "recognises them at" not in now and 'id="suggestion"' in now


def test_a_time_without_poses_points_to_the_newest_before_it(client, demo):
    page = client.get(f"/matches/{demo}/coach?t=400").text  # after the demo half
    assert 'id="no-poses"' in page and "No robot has poses in the seconds before 6:40.00" in page
    newest = client.get(f"/api/matches/{demo}/poses?t1=400&limit=100000").json()
    last = max(p["t"] for p in newest)
    assert f"/matches/{demo}/coach?t={last}" in page


@pytest.mark.parametrize("t", ["-1", "nan", "inf", "soon"])
def test_a_bad_review_time_is_a_422_naming_t(client, demo, t):
    r = client.get(f"/matches/{demo}/coach?t={t}")
    assert r.status_code == 422 and "<strong>t</strong>:" in r.text


def test_the_models_page_lists_the_trained_models(client, demo):
    page = client.get("/recognition").text
    assert "demo recognise (trained on the real first half, RoboCup 2023)" in page and "GoToOppGoal" in page
    assert "demo role (trained on the real first half, RoboCup 2023)" in page and "goalkeeper" in page
    assert "decides from" in page  # each model's one decision rule, in words
    # which model each one is, and why it was chosen: of each team, the one who came nearest its goal
    rows = page.split("<tr><td>")[1:]
    (role_row,) = [r for r in rows if "demo role" in r]
    assert '<td class="model-kind">keeper rule</td>' in role_row and "log loss" in role_row
    (behaviour_row,) = [r for r in rows if "demo recognise" in r]
    assert 'class="model-kind"' in behaviour_row and "training windows" in behaviour_row


def test_beliefs_are_reused_until_a_pose_they_read_arrives(app, demo, monkeypatch):
    from webapp import store
    from webapp.models import PoseCreate
    from webapp.recognition import online

    with Session(app.state.engine) as session:
        row = online.newest_model(session)
        computed = []
        original = online.beliefs_afresh
        monkeypatch.setattr(online, "beliefs_afresh", lambda *a: computed.append(a[2]) or original(*a))
        first = online.beliefs(session, demo, 60.0, row)
        again = online.beliefs(session, demo, 60.0, row)
        assert first and again == first and len(computed) == 1  # nothing it reads changed: reused
        again["b2"]["behaviour"] = "changed by a caller"
        assert online.beliefs(session, demo, 60.0, row) == first  # what is kept is not the caller's copy
        store.add_poses(session, demo, [PoseCreate(agent="b2", t=60.013, x=-600.0, y=100.0, theta=3.1)])
        session.commit()
        online.beliefs(session, demo, 60.0, row)
        assert len(computed) == 1  # after t: outside the window, still reused
        store.add_poses(session, demo, [PoseCreate(agent="b2", t=59.937, x=-700.0, y=100.0, theta=3.1)])  # late
        session.commit()
        online.beliefs(session, demo, 60.0, row)
        assert len(computed) == 2  # a pose that arrived late inside the window: computed afresh
        online.beliefs(session, demo, 61.0, row)
        assert len(computed) == 3


def test_one_rule_gives_the_answer_and_its_confidence(client, demo):
    """An undecided answer never shows a likeliest behaviour at the belief that would decide it; a decided one
    shows its calibrated belief; the suggestion counts decided players only."""
    beliefs = client.get(f"/api/matches/{demo}/beliefs").json()
    robots = beliefs["robots"]
    assert robots
    for b in robots.values():
        if b["behaviour"] == "undecided":
            assert b["confidence"] < b["needs"] <= 1.0
        else:
            assert b["confidence"] >= b["needs"]
            assert b["beliefs"][b["behaviour"]] == pytest.approx(b["confidence"], abs=1e-3)
    decided = [b["behaviour"] for b in robots.values() if b["behaviour"] != "undecided"]
    if beliefs.get("suggestion"):
        assert sum(beliefs["suggestion"]["counts"].values()) <= len(decided)
        assert "undecided" not in beliefs["suggestion"]["counts"]


@given(st.floats(0.0, 1.0), st.floats(0.01, 1.0))  # the product's threshold is at least an even split
def test_the_figures_shown_keep_the_rule_apart(confidence, min_belief):
    """Rounded to three places, an undecided answer's confidence stays below what the model decides from and a
    decided one's at or above it, each within a thousandth and a half of the belief."""
    from webapp.recognition import online

    label = "undecided" if confidence < min_belief else "GoToOppGoal"
    shown = online.shown(label, confidence, min_belief)
    assert (shown["confidence"] < shown["needs"]) is (label == "undecided")
    assert abs(shown["confidence"] - confidence) <= 1.5e-3 + 1e-9 and abs(shown["needs"] - min_belief) <= 5e-4 + 1e-9


@settings(deadline=None)  # the first example reads the spec once
@given(
    st.dictionaries(
        st.sampled_from([f"b{i}" for i in range(1, 8)]), st.sampled_from(["GoToOwnGoal", "GoToOppGoal", "undecided"])
    )
)
def test_the_suggestion_names_a_movement_only_where_most_decided_field_players_make_it(said):
    """The tactic answers the behaviour that more decided field players show than any other; a tie, or no decided
    field player, is "no clear movement". The goalkeeper (b1) is not a field player and never counts."""
    from webapp.recognition.online import suggestion

    society = load_society("thesis")
    field_players = {f"b{i}" for i in range(2, 8)}
    tactic = suggestion(society, {a: {"behaviour": b} for a, b in said.items()}, field_players)
    counted = [b for a, b in said.items() if a in field_players and b != "undecided"]
    own, opp = counted.count("GoToOwnGoal"), counted.count("GoToOppGoal")
    assert tactic is not None and tactic["counts"] == {
        k: v for k, v in (("GoToOwnGoal", own), ("GoToOppGoal", opp)) if v
    }
    assert tactic["when"] == ("GoToOwnGoal" if own > opp else "GoToOppGoal" if opp > own else "undecided")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    rows=st.lists(
        st.tuples(st.sampled_from(["b1", "b2", "o1"]), st.integers(0, 30), st.sampled_from([True, False, None])),
        max_size=30,
        unique_by=lambda r: (r[0], r[1]),
    ),
    t=st.integers(-1, 31),
)
def test_when_play_began_is_read_from_the_store_as_from_the_poses(app, match, rows, t):
    """The store's answer (two queries down the index) is the one `stretches_of_play` gives the same poses; each
    example empties the match's poses first, so the shared fixture holds nothing of the one before."""
    from sqlmodel import delete

    from webapp import store
    from webapp.models import Pose, PoseCreate
    from webapp.recognition import online
    from webapp.recognition.tracks import play_began, stretches_of_play

    poses = [PoseCreate(agent=a, t=k / 2, x=0.0, y=0.0, theta=0.0, playing=p) for a, k, p in rows]
    with Session(app.state.engine) as session:
        session.exec(delete(Pose).where(Pose.match_id == match["id"]))  # type: ignore[call-overload]
        if poses:
            store.add_poses(session, match["id"], poses)
        session.commit()
        stored = online.play_began_at(session, match["id"], t / 2)
    assert stored == play_began(stretches_of_play([p.t for p in poses], [p.playing for p in poses]), t / 2)


def test_the_stored_models_are_listed_newest_first(app, demo):
    from webapp.recognition import online

    with Session(app.state.engine) as session:
        models = online.stored_models(session)
        newest = {task: online.newest_model(session, task) for task in ("recognise", "role")}
    assert [m.id for m in models] == sorted((m.id for m in models), reverse=True) and len(models) == 2
    assert {m.task for m in models} == {"recognise", "role"}
    assert all(newest[m.task].id == m.id for m in models)  # one of each: each is its task's newest
