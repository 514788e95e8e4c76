"""The agents a match starts from, per rule set, and when its initial contracts may change."""

from webapp.contracts.roster import default_agents, players_per_team
from webapp.contracts.store import contracts_editable
from webapp.models import Match, MatchStatus
from webapp.society.spec import load_society


def test_the_thesis_match_has_six_robots_a_team_and_five_humans():
    thesis = load_society("thesis")
    keys = [a.key for a in default_agents(thesis, set())]
    assert keys == [f"b{n}" for n in range(1, 7)] + [f"h{n}" for n in range(1, 6)] + [f"o{n}" for n in range(1, 7)]
    teams = {a.key: a.team for a in default_agents(thesis, set())}
    assert teams["b1"].value == "home" and teams["o6"].value == "away" and teams["h3"] is None


def test_a_rule_set_of_gamecontroller_3_has_its_players_a_team():
    spl = load_society("spl-2023")
    assert players_per_team(spl) == 7  # GameController 3's Champions Cup, 2023: 7 players a team
    keys = [a.key for a in default_agents(spl, {"b1", "h4", "o7"})]
    assert "b7" in keys and "o6" in keys and not {"b1", "h4", "o7"} & set(keys) and len(keys) == 7 + 5 + 7 - 3


def test_initial_contracts_change_only_before_the_match_starts():
    assert contracts_editable(Match(name="m", home_team="A", away_team="B", status=MatchStatus.scheduled))
    for status in (MatchStatus.live, MatchStatus.paused, MatchStatus.finished):
        assert not contracts_editable(Match(name="m", home_team="A", away_team="B", status=status))
