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
from webapp.gamecontroller.versions import HSL_VERSIONS, dialect
from webapp.models import AgentCreate, Match, MatchCreate
from webapp.society import rule_set_names
from webapp.society.spec import load_society

OPERATOR = "h4"
# The rules a GameController 3 applies, by the version of its control data: 15 is the GameController of RoboCup
# 2023, 16 to 18 that of 2024-2025, whose last release the spl-2025 rule set follows; five players a team is
# the Challenge Shield (its params.yaml's playersPerTeam).
RULES_BY_VERSION = {15: "spl-2023", 16: "spl-2025", 17: "spl-2025", 18: "spl-2025"}
SHIELD = {"spl-2023": "spl-2023-shield"}


# The HSL's divisions (control data 19 and 20): one rule set per division and level, `hsl-2026-<division>-<level>`,
# each with its own params.yaml's playersPerTeam (the advanced level plays with more robots).
HSL_PREFIX = "hsl-2026-"


def hsl_rule_set(division: str, players_per_team: int) -> str:
    """The HSL rule set of a division (small, middle, large) whose team size is `players_per_team`; a size no
    level of the division has takes the level whose size is nearest (the advanced one when both are as near)."""
    levels = [n for n in rule_set_names() if n.startswith(f"{HSL_PREFIX}{division}-")] or [
        f"{HSL_PREFIX}middle-advanced"
    ]

    def distance(name: str) -> tuple[float, bool]:
        size = load_society(name).parameters["playersPerTeam"].value
        return abs(float(size) - players_per_team), not name.endswith("-advanced")

    return min(levels, key=distance)


def rule_set_for(version: int, players_per_team: int, configured: str = "", competition_type: int = 0) -> str:
    """The rule set of a match opened for a GameController of the GameController 3 line: `configured`
    (TOUCHLINE_GC3_RULE_SET) when set, else the one its version, team size and (the HSL's) division tell."""
    if configured:
        return configured
    if version in HSL_VERSIONS:
        division = dialect(version).competition_types.get(competition_type, "middle")
        return hsl_rule_set(division, players_per_team)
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
