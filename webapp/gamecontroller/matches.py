"""A match opened from GameController data, with its GC-op: one way for the bridge, the imports and the demo.

The GameController's changes are the acts of the rule set's `gamecontroller.actor` (the GC-op); whoever opens
a match from its data (a GameController 3 on the field network, a file of status messages, the demo's real
half) makes the agent that enacts that role, under the key the crew of the house gives the operator (h4; h1 to
h3 are the referees, h5 the team member), so a crew recorded later fits beside it.
"""

from __future__ import annotations

from sqlmodel import Session

from webapp import store
from webapp.contracts.store import assign_role
from webapp.models import AgentCreate, Match, MatchCreate
from webapp.society.spec import load_society

OPERATOR = "h4"
# The rules a GameController 3 applies, by the version of its control data: 15 is the GameController of RoboCup
# 2023, 16 to 18 that of 2024-2025, whose last release the spl-2025 rule set follows; five players a team is
# the Challenge Shield (its params.yaml's playersPerTeam).
RULES_BY_VERSION = {15: "spl-2023", 16: "spl-2025", 17: "spl-2025", 18: "spl-2025"}
SHIELD = {"spl-2023": "spl-2023-shield"}


def rule_set_for(version: int, players_per_team: int, configured: str = "") -> str:
    """The rule set of a match opened for a GameController 3: `configured` (TOUCHLINE_GC3_RULE_SET) when set, else
    the one its version and team size tell."""
    if configured:
        return configured
    rules = RULES_BY_VERSION.get(version, "spl-2025")
    return SHIELD.get(rules, rules) if players_per_team == 5 else rules


def open_match(session: Session, data: MatchCreate, operator_name: str, loc: tuple[str, ...]) -> Match:
    """A new match (set up, not started) with the agent `OPERATOR` enacting the rule set's GameController actor;
    `loc` names where the request came from in any refusal."""
    from webapp.gamecontroller.mapping import mapping_for

    match = store.create_match(session, data)
    store.add_agents(session, match, [AgentCreate(key=OPERATOR, name=operator_name)], loc=loc)
    assign_role(session, load_society(match.rule_set), match, OPERATOR, mapping_for(match.rule_set).actor)
    return match
