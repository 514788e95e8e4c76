# The Humanoid Soccer League's Large division, Advanced, as its GameController applies it in 2026: the Middle division's
# rule set (hsl-2026-middle-advanced) with this division's own params.yaml.
rule_set: hsl-2026-large-advanced
extends: hsl-2026-middle-advanced
title: "HSL 2026, Large division, Advanced (HSL GameController)"
description: >
  The Humanoid Soccer League of 2026, Large division, Advanced: five robots a side; the HSL's game as in the
  Middle division, Advanced (free kicks and throw-ins that stop play, play stopped, cautions and sending-off), with
  the numbers of this division's own params.yaml. Control data 19 and 20.
source: "HSL GameController of April 2026 (30a47f8), config/large_advanced/params.yaml"

competition:
  params: hsl-2026-04/large_advanced/params.yaml
  source: "HSL GameController of April 2026 (30a47f8), config/large_advanced/params.yaml"
  # the parameters it gives are those hsl-2026-middle-advanced reads
