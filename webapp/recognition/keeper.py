"""The keeper rule: of each team, the player who came nearest its own goal in the window is its goalkeeper.

The society gives every team one goalkeeper (cardinality 1), whose objective is the defended own goal; a keeper
who runs out to clear the ball is still the one of its team who comes back nearest the goal, while a field player
who covers the goal for a moment rarely gets nearer than its keeper. The rule reads one thing of a window
(features.came_nearest) and learns one thing from the training windows: how often each of its two answers was
right there (with one pseudo-window of each role, so a belief is never 0 or 1). That share is its belief, so the
answer and its confidence come from one rule and the confidence is a frequency the training windows measured.
A window without a team-mate to compare with gets the training windows' share of each role.

It learns far less of a player's style than the chains and the regression do, which is why it carries over from
one team's keeper to another's; it answers the goalkeeper question only (two roles).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from webapp.recognition.features import came_nearest
from webapp.recognition.labels import FIELD_PLAYER, GOALKEEPER
from webapp.recognition.model import Grid, decided
from webapp.recognition.tracks import Track

ROLES = (FIELD_PLAYER, GOALKEEPER)  # sorted, as the other models order their labels
NEAREST, NOT_NEAREST, ALONE = "nearest", "not nearest", "alone"


@dataclass
class KeeperRule:
    goal_x: float
    grid: Grid  # the field, one cell: the rule reads no position of its own
    min_belief: float = 0.5
    # per reading of the window (NEAREST, NOT_NEAREST, ALONE): the belief in each role
    table: dict[str, dict[str, float]] = field(default_factory=dict)
    labels: list[str] = field(default_factory=lambda: list(ROLES))

    # what the stored model's page and the online answer read, as of the other models
    context: tuple[str, ...] = ("team",)
    margin: float = 0.0
    temperature: float = 1.0

    @staticmethod
    def applies(classes: set[str]) -> bool:
        return classes == set(ROLES)

    def reading(self, track: Track) -> str:
        nearest = came_nearest(track, self.goal_x)
        return ALONE if nearest is None else (NEAREST if nearest else NOT_NEAREST)

    def fit(self, examples: list[tuple[Track, str]]) -> KeeperRule:
        counts = {r: dict.fromkeys(ROLES, 1.0) for r in (NEAREST, NOT_NEAREST, ALONE)}
        for track, label in examples:
            if label not in ROLES:
                raise ValueError(f"the keeper rule knows the roles {', '.join(ROLES)}, not {label!r}")
            reading = self.reading(track)
            counts[reading][label] += 1
            if reading != ALONE:
                counts[ALONE][label] += 1  # alone: the share of each role over all windows
        self.table = {r: {k: v / sum(c.values()) for k, v in c.items()} for r, c in counts.items()}
        return self

    def beliefs(self, track: Track, window: int | None = None) -> dict[str, float]:
        if window is not None and len(track) > window + 1:
            track = track.slice(len(track) - window - 1, len(track))
        return dict(self.table[self.reading(track)])

    def decide(self, track: Track, window: int | None = None) -> tuple[str, float, dict[str, float]]:
        return decided(self.beliefs(track, window), self.min_belief)

    def classify(self, track: Track) -> tuple[str, float]:
        said, _, post = self.decide(track)
        return said, abs(post[GOALKEEPER] - post[FIELD_PLAYER])

    def calibrate_belief(self, tracks: list[Track], share: float, window: int | None = None) -> float:
        """Always an even split: the rule has two beliefs a window can get (three with nobody beside it), and
        abstaining on one of them would abstain on a whole kind of window, not on the closest calls."""
        self.min_belief = 0.5
        return self.min_belief


def to_dict(model: KeeperRule) -> dict:
    return {
        "model": "keeper_rule",
        "goal_x": model.goal_x,
        "grid": [model.grid.nx, model.grid.ny, model.grid.length, model.grid.width],
        "min_belief": model.min_belief,
        "table": model.table,
    }


def from_dict(data: dict) -> KeeperRule:
    return KeeperRule(
        float(data["goal_x"]),
        Grid(*data["grid"]),
        float(data["min_belief"]),
        {r: dict(b) for r, b in data["table"].items()},
    )
