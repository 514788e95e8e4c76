# The Humanoid Soccer League's Small division, Advanced, as its GameController applies it in 2026: the Middle division's
# rule set (hsl-2026-middle-advanced) with this division's own params.yaml and its team size.
rule_set: hsl-2026-small-advanced
extends: hsl-2026-middle-advanced
title: "HSL 2026, Small division, Advanced (HSL GameController)"
description: >
  The Humanoid Soccer League of 2026, Small division, Advanced: seven robots a side; the HSL's game as in the
  Middle division, Advanced (free kicks and throw-ins that stop play, play stopped, cautions and sending-off), with
  the numbers of this division's own params.yaml. Control data 19 and 20.
source: "HSL GameController of April 2026 (30a47f8), config/small_advanced/params.yaml"

competition:
  params: hsl-2026-04/small_advanced/params.yaml
  source: "HSL GameController of April 2026 (30a47f8), config/small_advanced/params.yaml"
  # the parameters it gives are those hsl-2026-middle-advanced reads

replaced:
  roles[attacker].cardinality:
    why: "Seven players a team in the Small division, Advanced (params.yaml playersPerTeam): beside the goalkeeper, six field players."
    with: {min: 0, max: 5, text: "6 - x", complement_of: defender, together: 6}
  roles[defender].cardinality:
    why: "Seven players a team: at least one defender among the six field players."
    with: {min: 1, max: 6, text: "1 <= x <= 6"}
