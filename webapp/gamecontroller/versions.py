"""What each version of the control data means: one table per version the GameController has sent.

The byte layout of GameController 3's versions 15 to 18 is one (packets.CONTROL_GC3); the meaning of some values
is not. The tables follow GameController 3's own headers and encoder, read in its repository
(RoboCup-SPL/GameController3, `game_controller_msgs/headers/RoboCupGameControlData.h` and
`game_controller_msgs/src/control_message.rs`, the commits in docs/gamecontroller.md):

- 15, RoboCup 2023: states 0-4; competition type 1 the shared autonomy challenge; penalty codes 1-10, 14, 15; the
  kicking team always a team's number.
- 16, March 2024: penalty 11 is illegal motion in *initial*.
- 17, 2024: the standby state (5); penalty 11 becomes illegal motion in *standby*.
- 18, from July 2024 (GameController 3 v3.0.0 to the last release of 2025): the kicking team 255 when no team
  kicks (a dropped ball) or when the competition hides it from the players (`hide_kicking_side`: true data to
  monitors always names it); competition type 1 the most-passes leaderboard; outside a penalty shoot-out,
  penaltyShot carries the team's fallback mode.

Versions 19 and 20 are the Humanoid Soccer League's GameController, GameController 3's code rebranded in 2026
(RoboCup-HumanoidSoccerLeague/GameController, `game_controller_msgs/headers/RoboCupGameControlData.h` and
`control_message.rs`): a header of their own (competitionType is the division, `stopped` where competitionPhase
was) and RobotInfo with cautions:

- 19, HSL GameController 6 (German Open 2026): RobotInfo of 4 bytes (penalty, secsTillUnpenalised, warnings,
  cautions); penalty codes 1-11 (10 sent off, 11 substitute).
- 20, HSL GameController 7 (RoboCup 2026 on): RobotInfo of 3 bytes (no warnings); motion in stop (3) and cautioned
  (11) come in, so every code from 3 on moves (12 sent off, 13 substitute); a second caution is a sending-off.

Both: set plays 1-6 (direct and indirect free kick, penalty kick, throw-in, goal kick, corner kick; a kick-off is
sent as 0), game phase 2 the extra time, the kicking team 255 when none (a dropped ball).

Version 9 is the 2015 GameController (a layout of its own). A version not listed here is refused by the reader:
its values cannot be read as they mean.
"""

from __future__ import annotations

from dataclasses import dataclass, field

KICKING_NONE = 255


@dataclass(frozen=True)
class Dialect:
    version: int
    source: str
    states: dict[int, str]
    set_plays: dict[int, str]  # 0 (none, and the kick-off in GC 3) is not listed
    game_phases: dict[int, str]
    penalties: dict[int, str]  # the GameController's name of each code
    competition_types: dict[int, str] = field(default_factory=dict)
    competition_phases: dict[int, str] = field(default_factory=dict)
    kicking_none: bool = False  # 255 in kickingTeam names no team (version 9: a dropped ball)
    era: str = ""  # which GameController sends it, as the link page names it
    league: str = "spl"  # hsl: the Humanoid Soccer League's GameController (its divisions, `stopped`, cautions)
    warnings: bool = False  # RobotInfo carries warnings (version 19)

    def state(self, code: int) -> str:
        return self.states.get(code, f"state {code}")

    def penalty(self, code: int) -> str:
        return self.penalties.get(code, f"penalty {code}")


_STATES_GC3 = {0: "initial", 1: "ready", 2: "set", 3: "playing", 4: "finished"}
_SET_PLAYS_GC3 = {1: "goal kick", 2: "pushing free kick", 3: "corner kick", 4: "kick-in", 5: "penalty kick"}
_PHASES_GC3 = {0: "normal", 1: "penalty shoot-out", 2: "overtime", 3: "timeout"}
_PENALTIES_GC3 = {
    1: "illegal ball contact",  # ball holding or playing with arms/hands: GC 3 sends both as 1
    2: "player pushing",
    3: "illegal motion in set",
    4: "inactive player",
    5: "illegal position",
    6: "leaving the field",
    7: "request for pick-up",
    8: "local game stuck",
    9: "illegal position in set",
    10: "player stance",
    14: "substitute",
    15: "manual",
}
_PHASES_COMPETITION = {0: "round robin", 1: "play-off"}

DIALECTS: dict[int, Dialect] = {
    9: Dialect(
        9,
        "RoboCupGameControlData.h of the 2015 GameController",
        {0: "initial", 1: "ready", 2: "set", 3: "playing", 4: "finished"},
        {},
        {0: "normal", 1: "penalty shoot-out", 2: "overtime", 3: "timeout"},
        {
            1: "illegal ball contact",
            2: "player pushing",
            3: "illegal motion in set",
            4: "inactive player",
            5: "illegal defender",
            6: "leaving the field",
            7: "kick-off goal",
            8: "request for pick-up",
            9: "coach motion",
            14: "substitute",
            15: "manual",
        },
        competition_phases={0: "round robin", 1: "play-off", 2: "drop-in"},
        kicking_none=True,
        era="2015 GameController",
    ),
    15: Dialect(
        15,
        "GameController 3 of RoboCup 2023 (RoboCupGameControlData.h, version 15)",
        _STATES_GC3,
        _SET_PLAYS_GC3,
        _PHASES_GC3,
        _PENALTIES_GC3,
        {0: "normal", 1: "shared autonomy challenge"},
        _PHASES_COMPETITION,
        era="GameController 3, 2023",
    ),
    16: Dialect(
        16,
        "GameController 3 of March 2024 (control_message.rs: MotionInInitial is code 11)",
        _STATES_GC3,
        _SET_PLAYS_GC3,
        _PHASES_GC3,
        {**_PENALTIES_GC3, 11: "illegal motion in initial"},
        {0: "normal", 1: "shared autonomy challenge"},
        _PHASES_COMPETITION,
        era="GameController 3, 2024",
    ),
    17: Dialect(
        17,
        "GameController 3 of 2024 (the standby state; MotionInStandby is code 11)",
        {**_STATES_GC3, 5: "standby"},
        _SET_PLAYS_GC3,
        _PHASES_GC3,
        {**_PENALTIES_GC3, 11: "illegal motion in standby"},
        {0: "normal", 1: "shared autonomy challenge"},
        _PHASES_COMPETITION,
        era="GameController 3, 2024",
    ),
    18: Dialect(
        18,
        "GameController 3 from July 2024 (control_message.rs: KICKING_TEAM_NONE, most passes, standby)",
        {**_STATES_GC3, 5: "standby"},
        _SET_PLAYS_GC3,
        _PHASES_GC3,
        {**_PENALTIES_GC3, 11: "illegal motion in standby"},
        {0: "normal", 1: "most passes leaderboard"},
        _PHASES_COMPETITION,
        kicking_none=True,
        era="GameController 3, 2024-2025",
    ),
}
_STATES_HSL = {0: "initial", 1: "ready", 2: "set", 3: "playing", 4: "finished"}
_SET_PLAYS_HSL = {
    1: "direct free kick",
    2: "indirect free kick",
    3: "penalty kick",
    4: "throw-in",
    5: "goal kick",
    6: "corner kick",
}
_PHASES_HSL = {0: "normal", 1: "penalty shoot-out", 2: "extra time", 3: "timeout"}
DIVISIONS = {0: "small", 1: "middle", 2: "large"}  # competitionType: COMPETITION_TYPE_SMALL, _MIDDLE, _LARGE
_PENALTIES_19 = {
    1: "illegal positioning",
    2: "motion in set",
    3: "local game stuck",
    4: "incapable robot",
    5: "pick-up",
    6: "ball holding",
    7: "leaving the field",
    8: "playing with arms/hands",
    9: "pushing",
    10: "sent off",
    11: "substitute",
}
_PENALTIES_20 = {
    1: "illegal positioning",
    2: "motion in set",
    3: "motion in stop",
    4: "local game stuck",
    5: "incapable robot",
    6: "pick-up",
    7: "ball holding",
    8: "leaving the field",
    9: "playing with arms/hands",
    10: "pushing",
    11: "cautioned",
    12: "sent off",
    13: "substitute",
}
DIALECTS[19] = Dialect(
    19,
    "HSL GameController 6 of April 2026 (RoboCupGameControlData.h version 19: RobotInfo with warnings and cautions)",
    _STATES_HSL,
    _SET_PLAYS_HSL,
    _PHASES_HSL,
    _PENALTIES_19,
    DIVISIONS,
    kicking_none=True,
    era="HSL GameController 6, German Open 2026",
    league="hsl",
    warnings=True,
)
DIALECTS[20] = Dialect(
    20,
    "HSL GameController 7 (RoboCupGameControlData.h version 20: motion in stop, cautioned; RobotInfo of 3 bytes)",
    _STATES_HSL,
    _SET_PLAYS_HSL,
    _PHASES_HSL,
    _PENALTIES_20,
    DIVISIONS,
    kicking_none=True,
    era="HSL GameController 7, RoboCup 2026 on",
    league="hsl",
)
GC3_VERSIONS = (15, 16, 17, 18)
HSL_VERSIONS = (19, 20)
# The GameController 3 line: true data to monitors ("RGTD"), monitor requests, status messages "RGrt" 4
LINE_VERSIONS = GC3_VERSIONS + HSL_VERSIONS
KNOWN = tuple(sorted(DIALECTS))


def dialect(version: int) -> Dialect:
    """The table of a version the reader took (KeyError for any other: `packets.parse_control` refuses those)."""
    return DIALECTS[version]


def era(version: int | None) -> str:
    """How the link page names a version."""
    if version is None:
        return ""
    known = DIALECTS.get(version)
    return known.era if known is not None else f"version {version}"
