# The SPL as GameController 3 applies it in 2023 (its defaults at the Champions Cup): the thesis's society where it
# still holds. The coach left the rules in 2018, so its role, its scenes, its messages and the norms about them
# are removed (and everything formal that names them, listed on the society pages); the penalties are those of
# the 2023 rules with their durations and increments; set plays have their times; the field is that of 2020 on.
rule_set: spl-2023
extends: thesis
title: "SPL 2023 rules (GameController 3)"
description: >
  Today's Standard Platform League: seven robots a side, no coach, the 2023
  penalties (incremental ones grow by 10 s with each further penalty of the team), set plays, the field of 2020.
source: "RoboCup SPL rules 2023; GameController 3's 2023 defaults (shared/design/gamecontroller.md)"

# The numbers GameController 3 applies are read from its own params.yaml (competitions/README.md), not retyped.
competition:
  params: gc3-2023-07/champions_cup/params.yaml
  source: "GameController 3 of RoboCup 2023 (785860b), config/champions_cup/params.yaml"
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

parameters:
  penaltyAreaLength: {value: 1650, unit: mm, source: "SPL rules since 2020: penalty area 1,650 x 4,000 mm"}
  penaltyAreaWidth: {value: 4000, unit: mm, source: "SPL rules since 2020: penalty area 1,650 x 4,000 mm"}
  goalAreaLength: {value: 600, unit: mm, source: "SPL rules since 2020: goal area 600 x 2,200 mm"}
  goalAreaWidth: {value: 2200, unit: mm, source: "SPL rules since 2020: goal area 600 x 2,200 mm"}
  penaltyShootoutMax: {value: 6, unit: min, source: "GameController 3, 2023: 3 shots a team and 3 of sudden death, 30 s each (params.yaml penaltyShots, suddenDeathPenaltyShots, penaltyShotDuration)"}

removed:
  - what: role
    id: coach
    why: "The coach was removed from the SPL rules in 2018: no robot sits beside the field and no coach message is sent."
  - what: count-rule
    id: Pushing
    why: "The 2023 rules eject no one for repeated pushing: player pushing is an incremental penalty (45 s, 10 s more for each further penalty of the team)."
  - what: parameter
    id: pushingFreeCount
    why: "Only the Pushing count read it (the team's pushes before the escalation), which the 2023 rules do not have."
  - what: objective
    id: GC-op.o3
    why: "The GC-op's objective of handling coach messages: there are none."
  - what: scene
    id: message-tactics
    why: "The coach's scene: there is no coach."
  - what: scene
    id: communicate-coach-message
    why: "Coach messages through the GC-op: there is no coach."
  - what: monitor-norm
    id: check-each-message
    why: "No coach messages to check."
  - what: monitor-norm
    id: drop-failing-message
    why: "No coach messages to drop."
  - what: violation
    id: CoachMotion
    why: "A violation of the coach, who is no longer in the rules."
  - what: act
    id: send-message
    why: "The coach's message to the GC-op; the players' team messages go over the network within a budget instead."
  - what: act
    id: decide-tactic
    why: "The coach's decision."
  - what: act
    id: check-coach-message
    why: "The GC-op no longer checks coach messages."
  - what: act
    id: display
    why: "Coach messages are no longer shown."

replaced:
  roles[attacker].cardinality:
    why: "Seven players a team: beside the goalkeeper, six field players (the thesis's team had four, and a coach)."
    with: {min: 0, max: 5, text: "6 - x", complement_of: defender, together: 6}
  roles[defender].cardinality:
    why: "Seven players a team: at least one defender among the six field players."
    with: {min: 1, max: 6, text: "1 <= x <= 6"}
  sets.Penalty:
    why: "The 2023 penalties, as the GameController names them; the thesis's standard removal penalty stays for the norm library's sanctions."
    with: [standardRemovalPenalty, illegalBallContact, playerPushing, illegalMotionInSet, inactivePlayer, illegalPosition, leavingTheField,
           requestForPickup, localGameStuck, illegalPositionInSet, playerStance, pickup-removal-noreturn, disqualification]
  sets.GameSituation:
    why: "GameController 3's illegal communication (team_message.rs): a team over its message budget, or sending an illegal message, loses its goals for the game."
    with: [KickOff, ShootOut, GoalSaved, GoalScored, GameStuck, Stoppage, Violations, IllegalCommunication]
  sets.Violations:
    why: "The thesis's violations less the coach's."
    with: [Locomotion, BallHolding, Jamming, IllegalDefender, Pushing, ArmPlay, LeavingField, DamagingField, Inactive]
  game:
    why: >-
      GameController 3's game, where it differs from the thesis's: the 2023 penalties with their durations and
      increments, clocks that run in ready and playing only and hold at 0; set plays with their times (a penalty
      kick's from playing) and their end; the switch of halves lifts every penalty; a timeout and the mercy rule
      stop every penalty's timer; the mercy rule; the shoot-out of 3 shots and 3 of sudden death, 30 s each, its
      goals apart; illegal communication sets a team's score to 0; a play-off's clock stands in ready and set.
    with:
      source: "GameController 3's 2023 defaults (shared/design/gamecontroller.md)"
      states:
        act: inform
        receivers: [Robots, Players]
        values: [initial, ready, set, playing, finished]
        initial: initial
        running: [playing]
        running_once_played: [ready, set]
        next_half: {from: finished, to: ready}
        competition_phase: {predicate: competitionPhase, long: playOff, source: "GameController 3, timer.rs: RunCondition::Playing runs in ready and set only if the game is not long (a play-off)"}
        source: >-
          GameController 3, 2023: initial, ready (45 s), set, playing, finished (standby comes in 2024); the half's clock
          runs in playing, and in ready and set once the half has been played (after a goal) unless the game is a
          play-off (timer.rs), as secsRemaining shows in the real first half of RoboCup 2023 (B-Human vs HTWK
          Robots): it stands at 600 before the kick-off and falls through each of the four stops
      half:
        next: {act: adjust-clock, args: {state: half-game}}
        duration: $halfDuration
        lifts_penalties: true
        source: "GameController 3, 2023: halves of 600 s; actions/switch_half.rs: the switch of halves unpenalizes every robot"
      phases:
        act: inform
        predicate: gamePhase
        timeout: timeout
        timeout_stops_penalties: true
        source: "GameController 3, actions/timeout.rs: a timeout cancels every penalty's timer (the robot stays penalized until unpenalized) and ends the set play"
      shootout:
        phase: penaltyShootout
        shots: $penaltyShots
        sudden_death: $suddenDeathPenaltyShots
        shot: $penaltyShotDuration
        goals_apart: true
        source: >-
          GameController 3, params.yaml and actions/goal.rs: 3 shots a team, then 3 of sudden death, each shot 30 s
          of playing; a goal in the shoot-out is the shot's, not the match's
      goal:
        act: inform
        situation: GoalScored
        mercy: {difference: $mercyRule, state: finished, stops_penalties: true, source: "GameController 3, actions/goal.rs: at the mercy rule's goal difference the game is finished and every penalty's timer stops"}
        illegal_communication: {situation: IllegalCommunication, source: "GameController 3, actions/team_message.rs and goal.rs: the team's score is 0 and its later goals do not count"}
        source: "GameController 3: a goal (goal.rs: it ends the set play under way)"
      decisions: {act: decide-penalty, source: "Table B.7"}
      set_plays:
        act: inform
        predicate: setPlay
        durations: {kickOff: $kickOffDuration, kickIn: $kickInDuration, goalKick: $goalKickDuration, cornerKick: $cornerKickDuration,
                    pushingFreeKick: $pushingFreeKickDuration, penaltyKick: $penaltyKickDuration}
        from_playing: [penaltyKick]
        end: none
        source: >-
          GameController 3, 2023 set plays: duration each; a penalty kick has a ready and a set state first and its
          30 s start at playing (free_set_play.rs); the GameController ends a set play when its time runs out or
          the ball moves (finish_set_play.rs), recorded as setPlay(none)
      penalties:
        start:
          - {act: apply-penalty, source: "the a-ref removes the robot"}
          - {act: adjust-clock, args: {state: timed-penalty-started}, source: "the GameController starts the penalty's clock"}
        warn: {act: adjust-clock, args: {state: timed-penalty-10sec-left}, source: "10 s left"}
        end: {act: adjust-clock, args: {state: timed-penalty-ended}, source: "the robot may return"}
        timed:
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
        keeps_timer: [requestForPickup]
        clock:
          runs: [ready, playing]
          at_zero: holds
          source: >-
            GameController 3 (penalize.rs, timer.rs): a penalty's timer runs only in ready and playing
            (RunCondition::ReadyOrPlaying), so it stands in set, in a timeout and once the half is finished, and it
            is clipped at 0 with the robot still penalized until the operator unpenalizes it; motion in set expires
            by itself, which the GameController's own unpenalize records
        source: "GameController 3, 2023 penalties (\"+\" incremental: each further penalty of the team adds 10 s)"
      requests: {ask: request, decide: decide-request, apply: apply-request, source: "Tables B.5 to B.7"}
      stuck: {after: $gameStuck, by: robot, source: "Appendix D, GameStuck"}
  gamecontroller.penalties:
    why: "GameController 3 names the 2023 penalties: a packet's penalty becomes the penalty of these rules, so its duration and increment apply."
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
        11: {name: "illegal motion in standby (2024)", penalty: standardRemovalPenalty}
      18: *gc3-standby
