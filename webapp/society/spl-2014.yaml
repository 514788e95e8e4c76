# The SPL 2014 rulebook, where it differs from the thesis's values. A rule set overrides parameters only.
rule_set: spl-2014
extends: thesis
title: "SPL 2014 rulebook"
description: >
  The thesis's society with the coach-message rules of the 2014 SPL rulebook: longer messages, delivered late.
source: "RoboCup SPL rules 2014, the coach"
parameters:
  msgMaxBytes: {value: 40, unit: bytes, source: "SPL rules 2014, coach messages: at most 40 bytes"}
  msgDelayMin: {value: 3, unit: s, source: "SPL rules 2014, coach messages: delivered after a random delay of 3 to 6 s"}
  msgDelayMax: {value: 6, unit: s, source: "SPL rules 2014, coach messages: delivered after a random delay of 3 to 6 s"}
  coachMessageVersion: {value: 2, unit: count, source: "SPLCoachMessage.h of the 2014 GameController: SPLC version 2, 40 bytes"}

replaced:
  norm_library.violations[Pushing].count_rule:
    why: >-
      The 2014 GameController counted a team's pushing penalties in playing only, and per half (the count and the
      ejections were reset when the halves switched): a push called in ready or set does not count.
    with: {act: decide-penalty, free: $pushingFreeCount, every: 2, up_to: 12, per: half, in_states: [playing], escalated: disqualification,
           text: "countPerGameHalf <= 4 OR 4 + 2 * count (pushes in playing)",
           note: "the 2014 GameController: the team's 4th, 6th, 8th, 10th or 12th push in playing in a half ejects the robot"}
