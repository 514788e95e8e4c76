# The SPL's Challenge Shield of 2023: the Champions Cup's rules (spl-2023) with five robots a side, as GameController
# 3 applies them; its numbers come from the Challenge Shield's own params.yaml.
rule_set: spl-2023-shield
extends: spl-2023
title: "SPL 2023 Challenge Shield (GameController 3)"
description: >
  The 2023 Challenge Shield: the rules of spl-2023 with five robots a team, the GameController's Challenge Shield
  parameters.
source: "RoboCup SPL rules 2023; GameController 3 of RoboCup 2023, config/challenge_shield/params.yaml"

competition:
  params: gc3-2023-07/challenge_shield/params.yaml
  source: "GameController 3 of RoboCup 2023 (785860b), config/challenge_shield/params.yaml"
  # the parameters it gives are those spl-2023 reads from the Champions Cup's

replaced:
  roles[attacker].cardinality:
    why: "Five players a team: beside the goalkeeper, four field players."
    with: {min: 0, max: 3, text: "4 - x", complement_of: defender, together: 4}
  roles[defender].cardinality:
    why: "Five players a team: at least one defender among the four field players."
    with: {min: 1, max: 4, text: "1 <= x <= 4"}
