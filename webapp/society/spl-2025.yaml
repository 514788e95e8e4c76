# The SPL as the last GameController 3 applies it (its release of 2025; the tree of March 2026): spl-2023 with the
# standby state and its motion penalty, and the numbers of that GameController's own params.yaml.
rule_set: spl-2025
extends: spl-2023
title: "SPL 2025 rules (the last GameController 3)"
description: >
  The Standard Platform League under the GameController 3 of 2024-2025 (control data 16 to 18): the 2023 rules with
  the standby state before ready, motion in standby (45 s), and that GameController's parameters.
source: "RoboCup SPL rules 2025; GameController 3 of March 2026 (36353e4), config/champions_cup/params.yaml"

competition:
  params: gc3-2026-03/champions_cup/params.yaml
  source: "GameController 3 of March 2026 (36353e4), config/champions_cup/params.yaml"
  parameters:
    # the fields spl-2023 reads, and the one penalty this GameController adds
    halfDuration: halfDuration
    halfTimeBreak: halfTimeBreakDuration
    kickoffReadyMax: setPlays.kickOff.readyDuration
    timeoutMax: timeoutDuration
    playersPerTeam: playersPerTeam
    messageBudget: messagesPerTeam
    messagesPerExtraMinute: messagesPerTeamPerExtraMinute
    kickOffDuration: setPlays.kickOff.duration
    kickInDuration: setPlays.kickIn.duration
    goalKickDuration: setPlays.goalKick.duration
    cornerKickDuration: setPlays.cornerKick.duration
    pushingFreeKickDuration: setPlays.pushingFreeKick.duration
    penaltyKickDuration: setPlays.penaltyKick.duration
    penaltyShots: penaltyShots
    suddenDeathPenaltyShots: suddenDeathPenaltyShots
    penaltyShotDuration: penaltyShotDuration
    penaltyPickedUp: penalties.pickedUp.duration
    penaltyFallenInactive: penalties.fallenInactive.duration
    penaltyLocalGameStuck: penalties.localGameStuck.duration
    penaltyIllegalPositionInSet: penalties.illegalPositionInSet.duration
    penaltyMotionInSet: penalties.motionInSet.duration
    penaltyIllegalPosition: penalties.illegalPosition.duration
    penaltyBallHolding: penalties.ballHolding.duration
    penaltyPlayerStance: penalties.playerStance.duration
    penaltyPlayerPushing: penalties.playerPushing.duration
    penaltyLeavingTheField: penalties.leavingTheField.duration
    incrementIllegalPosition: penalties.illegalPosition.incremental ? penaltyDurationIncrement
    incrementBallHolding: penalties.ballHolding.incremental ? penaltyDurationIncrement
    incrementPlayerStance: penalties.playerStance.incremental ? penaltyDurationIncrement
    incrementPlayerPushing: penalties.playerPushing.incremental ? penaltyDurationIncrement
    incrementLeavingTheField: penalties.leavingTheField.incremental ? penaltyDurationIncrement
    penaltyMotionInStandby: penalties.motionInStandby.duration

replaced:
  sets.Penalty:
    why: "The 2023 penalties and motion in standby (GameController 3 from 2024: a robot that moves in standby)."
    with: [standardRemovalPenalty, illegalBallContact, playerPushing, illegalMotionInSet, illegalMotionInStandby, inactivePlayer,
           illegalPosition, leavingTheField, requestForPickup, localGameStuck, illegalPositionInSet, playerStance,
           pickup-removal-noreturn, disqualification]
  game.states:
    why: "GameController 3 from 2024 (control data 17 on): standby, between initial and ready."
    with:
      act: inform
      receivers: [Robots, Players]
      values: [initial, standby, ready, set, playing, finished]
      initial: initial
      running: [playing]
      running_once_played: [ready, set]
      next_half: {from: finished, to: ready}
      competition_phase: {predicate: competitionPhase, long: playOff, source: "GameController 3, timer.rs: RunCondition::Playing runs in ready and set only if the game is not long (a play-off)"}
      source: "GameController 3 of 2025 (control_message.rs: STATE_STANDBY 5); the clock as in spl-2023"
  game.penalties.timed:
    why: "The 2023 penalties, and motion in standby with its 45 s."
    with:
      standardRemovalPenalty: {duration: $srpDuration, warning: $srpWarningAt, source: "45 s"}
      requestForPickup: {duration: $penaltyPickedUp, source: "picked up"}
      inactivePlayer: {duration: $penaltyFallenInactive, source: "fallen or inactive"}
      localGameStuck: {duration: $penaltyLocalGameStuck, source: "local game stuck"}
      illegalPositionInSet: {duration: $penaltyIllegalPositionInSet, source: "illegal position in set"}
      illegalMotionInSet: {duration: $penaltyMotionInSet, source: "motion in set"}
      illegalPosition: {duration: $penaltyIllegalPosition, increment: $incrementIllegalPosition, source: "illegal position"}
      illegalBallContact: {duration: $penaltyBallHolding, increment: $incrementBallHolding, source: "ball holding, arms or hands"}
      playerStance: {duration: $penaltyPlayerStance, increment: $incrementPlayerStance, source: "player stance"}
      playerPushing: {duration: $penaltyPlayerPushing, increment: $incrementPlayerPushing, source: "player pushing"}
      leavingTheField: {duration: $penaltyLeavingTheField, increment: $incrementLeavingTheField, source: "leaving the field"}
      illegalMotionInStandby: {duration: $penaltyMotionInStandby, source: "motion in standby"}
  gamecontroller.penalties:
    why: "Code 11 is motion in standby from control data 17 on; it is this rule set's own penalty."
    with:
      9:
        1: {name: "illegal ball contact", violation: BallHolding, penalty: standardRemovalPenalty}
        2: {name: "player pushing", violation: Pushing, penalty: standardRemovalPenalty}
        3: {name: "illegal motion in set", penalty: standardRemovalPenalty}
        4: {name: "inactive player", violation: Inactive, penalty: standardRemovalPenalty}
        5: {name: "illegal defender", violation: IllegalDefender, penalty: standardRemovalPenalty}
        6: {name: "leaving the field", violation: LeavingField, penalty: standardRemovalPenalty}
        7: {name: "kick-off goal", penalty: standardRemovalPenalty}
        8: {name: "request for pick-up", penalty: standardRemovalPenalty}
        14: {name: "substitute", substitute: true}
        15: {name: "manual", penalty: HrefDecision}
      # GameController 3: versions 15 to 18 share their codes but 11 (versions.py). Code 1 is ball holding *or*
      # playing with arms/hands (GC 3 sends both as 1): the packet cannot tell which violation it was.
      15: &gc3
        1: {name: "illegal ball contact (ball holding, or arms/hands)", penalty: illegalBallContact}
        2: {name: "player pushing", violation: Pushing, penalty: playerPushing}
        3: {name: "illegal motion in set", penalty: illegalMotionInSet}
        4: {name: "inactive player", violation: Inactive, penalty: inactivePlayer}
        5: {name: "illegal position", violation: IllegalDefender, penalty: illegalPosition}
        6: {name: "leaving the field", violation: LeavingField, penalty: leavingTheField}
        7: {name: "request for pick-up", penalty: requestForPickup}
        8: {name: "local game stuck", violation: Inactive, penalty: localGameStuck}
        9: {name: "illegal position in set", penalty: illegalPositionInSet}
        10: {name: "player stance", penalty: playerStance}
        14: {name: "substitute", substitute: true}
        15: {name: "manual", penalty: HrefDecision}
      16:
        <<: *gc3
        11: {name: "illegal motion in initial (2024)", penalty: standardRemovalPenalty}
      17: &gc3-standby
        <<: *gc3
        11: {name: "illegal motion in standby", penalty: illegalMotionInStandby}
      18: *gc3-standby
