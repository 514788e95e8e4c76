# The Humanoid Soccer League's Middle division, Advanced, as its GameController applies it in 2026 (the GameController
# 3 line rebranded; control data 19 and 20): where SPL teams such as B-Human played RoboCup 2026. The thesis's
# society where it still holds, as spl-2023 keeps it (no coach robot); the HSL's own game: free kicks and throw-ins as
# set plays that stop play, `stopped` as a state of its own in which every clock stands, cautions and the sending-off
# of a second caution, its penalties with their durations and increments, extra time, its numbers from the
# division's own params.yaml. The other five divisions derive from this one.
rule_set: hsl-2026-middle-advanced
extends: spl-2023
title: "HSL 2026, Middle division, Advanced (HSL GameController)"
description: >
  The Humanoid Soccer League of 2026, Middle division, Advanced: five robots a side, no coach robot (as in the SPL
  since 2018), rules closer to football: direct and indirect free kicks, throw-ins, goal and corner kicks, each of
  which stops play until it is taken; play stopped by the referee, when every clock stands; cautions (yellow
  cards), a second one a sending-off (red); penalties of 30 s that grow by 15 s with each further incremental
  penalty of the team; a 12,000-message team budget; halves of 10 minutes. Control data 19 (German Open 2026) and
  20 (RoboCup 2026 on). One of the HSL's six divisions (small, middle, large; each advanced or foundation), each a
  rule set of its own with its own params.yaml.
source: "HSL GameController (RoboCup-HumanoidSoccerLeague/GameController) of April 2026 (30a47f8), config/middle_advanced/params.yaml; control data 19 and 20 (shared/design/gamecontroller.md, \"The league since 2026\")"

competition:
  params: hsl-2026-04/middle_advanced/params.yaml
  source: "HSL GameController of April 2026 (30a47f8), config/middle_advanced/params.yaml"
  parameters:
    halfDuration: halfDuration
    halfTimeBreak: halfTimeBreakDuration
    mercyRule: mercyRuleScoreDifference
    kickoffReadyMax: setPlays.kickOff.readyDuration
    timeoutMax: timeoutDuration
    playersPerTeam: playersPerTeam
    messageBudget: messagesPerTeam
    messagesPerExtraMinute: messagesPerTeamPerExtraMinute
    kickOffDuration: setPlays.kickOff.duration
    directFreeKickDuration: setPlays.directFreeKick.duration
    indirectFreeKickDuration: setPlays.indirectFreeKick.duration
    penaltyKickDuration: setPlays.penaltyKick.duration
    throwInDuration: setPlays.throwIn.duration
    goalKickDuration: setPlays.goalKick.duration
    cornerKickDuration: setPlays.cornerKick.duration
    penaltyShots: penaltyShots
    suddenDeathPenaltyShots: suddenDeathPenaltyShots
    penaltyShotDuration: penaltyShotDuration
    penaltyIllegalPositioning: penalties.illegalPositioning.duration
    penaltyMotionInSet: penalties.motionInSet.duration
    penaltyLocalGameStuck: penalties.localGameStuck.duration
    penaltyIncapableRobot: penalties.incapableRobot.duration
    penaltyPickedUp: penalties.pickedUp.duration
    penaltyBallHolding: penalties.ballHolding.duration
    penaltyLeavingTheField: penalties.leavingTheField.duration
    penaltyArmsHands: penalties.playingWithArmsHands.duration
    penaltyPushing: penalties.pushing.duration
    incrementIllegalPositioning: penalties.illegalPositioning.incremental ? penaltyDurationIncrement
    incrementPickedUp: penalties.pickedUp.incremental ? penaltyDurationIncrement
    incrementBallHolding: penalties.ballHolding.incremental ? penaltyDurationIncrement
    incrementLeavingTheField: penalties.leavingTheField.incremental ? penaltyDurationIncrement
    incrementArmsHands: penalties.playingWithArmsHands.incremental ? penaltyDurationIncrement
    incrementPushing: penalties.pushing.incremental ? penaltyDurationIncrement

parameters:
  penaltyShootoutMax: {value: 12, unit: min, source: "HSL GameController, params.yaml: 3 shots a team and 3 of sudden death (penaltyShots, suddenDeathPenaltyShots), 60 s each (penaltyShotDuration)"}

removed:
  - what: parameter
    id: kickInDuration
    why: "The HSL has no kick-in: a ball over the touch line is a throw-in (throwInDuration)."
  - what: parameter
    id: pushingFreeKickDuration
    why: "The HSL's fouls give direct or indirect free kicks (directFreeKickDuration, indirectFreeKickDuration), not the SPL's pushing free kick."
  - what: parameter
    id: penaltyFallenInactive
    why: "The HSL's incapable robot (penaltyIncapableRobot) takes the place of the SPL's fallen or inactive player."
  - what: parameter
    id: penaltyIllegalPositionInSet
    why: "The HSL has one illegal positioning (penaltyIllegalPositioning), in set as in playing."
  - what: parameter
    id: penaltyIllegalPosition
    why: "The HSL's illegal positioning is penaltyIllegalPositioning."
  - what: parameter
    id: penaltyPlayerStance
    why: "The HSL has no player stance penalty."
  - what: parameter
    id: penaltyPlayerPushing
    why: "The HSL's pushing is penaltyPushing."
  - what: parameter
    id: incrementIllegalPosition
    why: "The HSL's increment of illegal positioning is incrementIllegalPositioning."
  - what: parameter
    id: incrementPlayerStance
    why: "The HSL has no player stance penalty."
  - what: parameter
    id: incrementPlayerPushing
    why: "The HSL's increment of pushing is incrementPushing."

replaced:
  roles[attacker].cardinality:
    why: "Five players a team in the Middle division, Advanced (params.yaml playersPerTeam): beside the goalkeeper, four field players."
    with: {min: 0, max: 3, text: "4 - x", complement_of: defender, together: 4}
  roles[defender].cardinality:
    why: "Five players a team: at least one defender among the four field players."
    with: {min: 1, max: 4, text: "1 <= x <= 4"}
  sets.Penalty:
    why: "The HSL's penalties as its GameController names them (types.rs, Penalty), with cautions and the sending-off; the thesis's standard removal penalty stays for the norm library's sanctions."
    with: [standardRemovalPenalty, illegalPositioning, motionInSet, motionInStop, localGameStuck, incapableRobot, requestForPickup,
           ballHolding, leavingTheField, playingWithArmsHands, pushing, cautioned, sentOff, pickup-removal-noreturn, disqualification]
  game:
    why: >-
      The HSL GameController's game: the clock as GameController 3's, but standing whenever play is stopped; free
      kicks, throw-ins, goal and corner kicks as set plays that stop play and run their time while it is not stopped,
      a penalty kick with a ready and a set state first; cautions and the sending-off of a second one; its penalties
      with their durations and increments; the mercy rule of 10 goals; the shoot-out of 3 shots and 3 of sudden
      death, 60 s each; a timeout stops every penalty's timer; the switch of halves lifts every penalty.
    with:
      source: "HSL GameController of April 2026 (game_controller_core, params.yaml of the division)"
      states:
        act: inform
        receivers: [Robots, Players]
        values: [initial, ready, set, playing, finished]
        initial: initial
        running: [playing]
        running_once_played: [ready, set]
        next_half: {from: finished, to: ready}
        source: >-
          HSL GameController, types.rs and control_message.rs: initial, ready, set, playing, finished (a timeout is
          sent as initial with the game phase timeout); timer.rs: the half's clock runs in playing, and in ready and
          set once the half has been played, never while play is stopped (the HSL has no play-off's long game)
      stopped:
        act: inform
        predicate: play
        stop: stopped
        resume: resumed
        source: >-
          HSL GameController, actions/stop_play.rs (stop and resume play, apart from the state) and
          start_set_play.rs (a set play without a ready state stops play); timer.rs: no timer runs while play is
          stopped (every run condition holds `!game.stopped`)
      half:
        next: {act: adjust-clock, args: {state: half-game}}
        duration: $halfDuration
        lifts_penalties: true
        source: "HSL GameController, actions/switch_half.rs: halves of 600 s; the switch of halves unpenalizes every robot but the substitutes"
      phases:
        act: inform
        predicate: gamePhase
        timeout: timeout
        timeout_stops_penalties: true
        source: "HSL GameController, actions/timeout.rs: a timeout cancels every penalty's timer and ends the set play; game phase 2 is the extra time"
      shootout:
        phase: penaltyShootout
        shots: $penaltyShots
        sudden_death: $suddenDeathPenaltyShots
        shot: $penaltyShotDuration
        goals_apart: true
        source: "HSL GameController, params.yaml and actions/goal.rs: 3 shots a team, then 3 of sudden death, each shot 60 s of playing; a shot's goal is the shot's"
      goal:
        act: inform
        situation: GoalScored
        mercy: {difference: $mercyRule, state: finished, stops_penalties: true, source: "HSL GameController, actions/goal.rs: at the mercy rule's goal difference the game is finished and every penalty's timer stops"}
        illegal_communication: {situation: IllegalCommunication, source: "HSL GameController, actions/team_message.rs and goal.rs: a team over its budget scores no more"}
        source: "HSL GameController, actions/goal.rs: a goal, then a kick-off for the other team"
      decisions: {act: decide-penalty, source: "Table B.7"}
      cautions:
        act: inform
        caution: caution
        warning: warning
        sending_off: 2
        penalty: sentOff
        source: >-
          HSL GameController, actions/penalize.rs: a caution (yellow card) is counted on the robot; at the second the
          robot is sent off (its cautions back to 0), which lasts for the game; warnings (version 19) are counted
      set_plays:
        act: inform
        predicate: setPlay
        durations: {kickOff: $kickOffDuration, directFreeKick: $directFreeKickDuration, indirectFreeKick: $indirectFreeKickDuration,
                    penaltyKick: $penaltyKickDuration, throwIn: $throwInDuration, goalKick: $goalKickDuration,
                    cornerKick: $cornerKickDuration}
        from_playing: [penaltyKick]
        end: none
        source: >-
          HSL GameController, params.yaml and actions/start_set_play.rs: a set play without a ready state stops play
          and its time (45 s) runs while play is not stopped; a penalty kick has a ready state (45 s) and a set state
          first and its 60 s start at playing; finish_set_play.rs ends it, recorded as setPlay(none)
      penalties:
        start:
          - {act: apply-penalty, source: "the a-ref removes the robot"}
          - {act: adjust-clock, args: {state: timed-penalty-started}, source: "the GameController starts the penalty's clock"}
        warn: {act: adjust-clock, args: {state: timed-penalty-10sec-left}, source: "10 s left"}
        end: {act: adjust-clock, args: {state: timed-penalty-ended}, source: "the robot may return"}
        timed:
          standardRemovalPenalty: {duration: $srpDuration, warning: $srpWarningAt, source: "45 s (the norm library's sanction)"}
          illegalPositioning: {duration: $penaltyIllegalPositioning, increment: $incrementIllegalPositioning, source: "illegal positioning"}
          motionInSet: {duration: $penaltyMotionInSet, source: "motion in set"}
          localGameStuck: {duration: $penaltyLocalGameStuck, source: "local game stuck"}
          incapableRobot: {duration: $penaltyIncapableRobot, source: "incapable robot"}
          requestForPickup: {duration: $penaltyPickedUp, increment: $incrementPickedUp, source: "picked up"}
          ballHolding: {duration: $penaltyBallHolding, increment: $incrementBallHolding, source: "ball holding"}
          leavingTheField: {duration: $penaltyLeavingTheField, increment: $incrementLeavingTheField, source: "leaving the field"}
          playingWithArmsHands: {duration: $penaltyArmsHands, increment: $incrementArmsHands, source: "playing with arms or hands"}
          pushing: {duration: $penaltyPushing, increment: $incrementPushing, source: "pushing"}
        clock:
          runs: [ready, playing]
          at_zero: holds
          source: >-
            HSL GameController (penalize.rs, timer.rs): a penalty's timer runs in ready and playing while play is not
            stopped (RunCondition::ReadyOrPlaying), is clipped at 0 with the robot penalized until it is unpenalized;
            motion in set expires by itself; a sending-off has no timer
        source: "HSL GameController of April 2026, params.yaml: 30 s each (motion in set 10 s), + 15 s for each further incremental penalty of the team"
      requests: {ask: request, decide: decide-request, apply: apply-request, source: "Tables B.5 to B.7"}
      stuck: {after: $gameStuck, by: robot, source: "Appendix D, GameStuck"}
  gamecontroller.changes[set_play].values:
    why: "The HSL's set play codes (RoboCupGameControlData.h, versions 19 and 20): free kicks, a penalty kick, a throw-in, goal and corner kicks; a kick-off is sent as 0."
    with: {0: ~, 1: directFreeKick, 2: indirectFreeKick, 3: penaltyKick, 4: throwIn, 5: goalKick, 6: cornerKick}
  gamecontroller.changes[game_phase].values:
    why: "The HSL's game phases: game phase 2 is the extra time (GAME_PHASE_EXTRA_TIME)."
    with: {0: normal, 1: penaltyShootout, 2: extraTime, 3: timeout}
  gamecontroller.penalties:
    why: "The HSL GameController's penalty codes: version 19 (April 2026) and version 20 (RoboCup 2026 on), where motion in stop and cautioned come in and every code from 3 on moves. An incapable robot is the norm library's Inactive; a local game stuck is the referee's judgment of the play around a robot, no violation of its own."
    with:
      19:
        1: {name: "illegal positioning", penalty: illegalPositioning}
        2: {name: "motion in set", penalty: motionInSet}
        3: {name: "local game stuck", penalty: localGameStuck}
        4: {name: "incapable robot", violation: Inactive, penalty: incapableRobot}
        5: {name: "pick-up", penalty: requestForPickup}
        6: {name: "ball holding", violation: BallHolding, penalty: ballHolding}
        7: {name: "leaving the field", violation: LeavingField, penalty: leavingTheField}
        8: {name: "playing with arms/hands", violation: ArmPlay, penalty: playingWithArmsHands}
        9: {name: "pushing", violation: Pushing, penalty: pushing}
        10: {name: "sent off", penalty: sentOff, sent_off: true}
        11: {name: "substitute", substitute: true}
      20:
        1: {name: "illegal positioning", penalty: illegalPositioning}
        2: {name: "motion in set", penalty: motionInSet}
        3: {name: "motion in stop", penalty: motionInStop}
        4: {name: "local game stuck", penalty: localGameStuck}
        5: {name: "incapable robot", violation: Inactive, penalty: incapableRobot}
        6: {name: "pick-up", penalty: requestForPickup}
        7: {name: "ball holding", violation: BallHolding, penalty: ballHolding}
        8: {name: "leaving the field", violation: LeavingField, penalty: leavingTheField}
        9: {name: "playing with arms/hands", violation: ArmPlay, penalty: playingWithArmsHands}
        10: {name: "pushing", violation: Pushing, penalty: pushing}
        11: {name: "cautioned", penalty: cautioned}
        12: {name: "sent off", penalty: sentOff, sent_off: true}
        13: {name: "substitute", substitute: true}
