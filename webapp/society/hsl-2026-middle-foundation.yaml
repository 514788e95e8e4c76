# The Humanoid Soccer League's Middle division, Foundation, as its GameController applies it in 2026: the Middle division's
# rule set (hsl-2026-middle-advanced) with this division's own params.yaml and its team size.
rule_set: hsl-2026-middle-foundation
extends: hsl-2026-middle-advanced
title: "HSL 2026, Middle division, Foundation (HSL GameController)"
description: >
  The Humanoid Soccer League of 2026, Middle division, Foundation: three robots a side; the HSL's game as in the
  Middle division, Advanced (free kicks and throw-ins that stop play, play stopped, cautions and sending-off), with
  the numbers of this division's own params.yaml. Control data 19 and 20.
source: "HSL GameController of April 2026 (30a47f8), config/middle_foundation/params.yaml"

competition:
  params: hsl-2026-04/middle_foundation/params.yaml
  source: "HSL GameController of April 2026 (30a47f8), config/middle_foundation/params.yaml"
  # the parameters it gives are those hsl-2026-middle-advanced reads

replaced:
  roles[attacker].cardinality:
    why: "Three players a team in the Middle division, Foundation (params.yaml playersPerTeam): beside the goalkeeper, two field players."
    with: {min: 0, max: 1, text: "2 - x", complement_of: defender, together: 2}
  roles[defender].cardinality:
    why: "Three players a team: at least one defender among the two field players."
    with: {min: 1, max: 2, text: "1 <= x <= 2"}
  formations:
    why: "The thesis's formations are of five robots; with 3 a team, each keeps its idea on 3 robots."
    with:
      - id: offensive
        source: "3.3.4: an initial formation of mainly attackers, on 3 robots"
        contracts: {b1: goalkeeper, b2: defender, b3: attacker, h1: h-ref, h2: a-ref, h3: a-ref, h4: GC-op, h5: h-tm}
      - id: defensive
        source: "Touchline: the offensive formation turned around (mainly defenders), on 3 robots"
        contracts: {b1: goalkeeper, b2: defender, b3: defender, h1: h-ref, h2: a-ref, h3: a-ref, h4: GC-op, h5: h-tm}
