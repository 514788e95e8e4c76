"""The agents a match starts from (thesis 3.2.2): our robots b1.., the humans h1-h5, the opponent's robots o1..,
as many robots a team as the rule set's players."""

from __future__ import annotations

from collections.abc import Container

from webapp.models import AgentCreate, TeamSide
from webapp.society.spec import Society

HUMANS = 5  # h1 head referee, h2 and h3 assistants, h4 GC-op, h5 team member (3.2.2)
THESIS_ROBOTS = 6  # b1-b6, the coach robot among them, where a rule set names no set of robots


def players_per_team(society: Society) -> int:
    """The robots of a team: the rule set's `playersPerTeam`, else the size of its set of Robots (the thesis's)."""
    if "playersPerTeam" in society.parameters:
        return int(society.parameters["playersPerTeam"].value)
    return len(society.identifiers.sets.get("Robots", ())) or THESIS_ROBOTS


def default_agents(society: Society, present: Container[str]) -> list[AgentCreate]:
    """The rule set's agents of a match that are not there yet."""
    players = players_per_team(society)
    wanted = (
        [AgentCreate(key=f"b{n}", team=TeamSide.home) for n in range(1, players + 1)]
        + [AgentCreate(key=f"h{n}") for n in range(1, HUMANS + 1)]
        + [AgentCreate(key=f"o{n}", team=TeamSide.away) for n in range(1, players + 1)]
    )
    return [a for a in wanted if a.key not in present]
