# The SPL robot soccer society of the thesis "Agent Organization Framework for Coordinated Multi-Robot
# Soccer" (chapter 3, appendices A-E), as data. This is the default rule set.
#
# Every norm, objective, result, landmark and right below is text in the semi-formal norm language
# (webapp/society/norms.lark) and is parsed when the spec loads. Numbers sit in `parameters`, each with its
# source, and norms refer to them as $name. Where the thesis text has a slip, the spec says what it wrote in
# `errata`; where the thesis itself admits a gap, `known_gaps` says so, and `touchline verify` reports each one.

rule_set: thesis
title: "The thesis's SPL society (default)"
description: >
  Roles, scenes, norms and parameters as the thesis defines them; chapter 3 reads the 2014 SPL rules.
source: "Thesis, chapter 3 and appendices A-E"

parameters:
  msgMaxBytes: {value: 20, unit: bytes, source: "Appendix B, Msg-Requirements: size <= 20 bytes"}
  msgMinInterval: {value: 10, unit: s, source: "Appendix B, Msg-Requirements: time-since-last-msg >= 10 sec; Table 3.5 wait(10s)"}
  msgDelayMin: {value: 0, unit: s, source: "The thesis forwards a checked message at once (Table C.5)"}
  msgDelayMax: {value: 0, unit: s, source: "The thesis forwards a checked message at once (Table C.5)"}
  srpDuration: {value: 45, unit: s, source: "Table C.8: remove p from the field for 45 seconds"}
  srpWarningAt: {value: 35, unit: s, source: "Table C.8: adjust-clock(timed-penalty-10-sec-left, 35sec)"}
  kickoffReadyMax: {value: 45, unit: s, source: "Table C.7: walk(p, legalPos(p, ownHalf, <= 45 sec))"}
  gameStuck: {value: 15, unit: s, source: "Appendix D, GameStuck: NOT game-changed('playing', > 15sec)"}
  timeoutMax: {value: 5, unit: min, source: "Table B.5: finish(TimeOut, < 5min)"}
  readyToPlayMax: {value: 2, unit: min, source: "Table B.5: ready-to-play(r, <= 2min)"}
  ballHoldingMax: {value: 10, unit: s, source: "Table B.2: hold(ball, < 10s); Appendix D, BallHolding: > 10sec"}
  goalSavedLift: {value: 1, unit: s, source: "Appendix D, GoalSaved: lifted(goalkeeper, ball, > 1sec)"}
  fallenGetUp: {value: 5, unit: s, source: "Appendix D, Inactive 1: falling(p) AND NOT getting-up(p, < 5sec)"}
  fallenDefiniteRemoval: {value: 20, unit: s, source: "Appendix D, Inactive 2: NOT getting-up(p, > 20sec)"}
  inactiveAfter: {value: 10, unit: s, source: "Appendix D, Inactive 1: NOT walks / NOT searches (p, ..., > 10sec)"}
  stuckInGoalnet: {value: 5, unit: s, source: "Appendix D, LeavingField: is-stuck(p, in(goalnet), > 5sec)"}
  ballInPlayAfter: {value: 10, unit: s, source: "Table B.8 and Table C.7: RobotState('playing', >= 10 sec)"}
  countAloudLast: {value: 5, unit: s, source: "Table B.8: count-aloud(last-5sec, {half-game, end-game})"}
  pushingFreeCount: {value: 4, unit: count, source: "Appendix D, Pushing: countPerGameHalf <= 4"}
  lateEntryMax: {value: 120, unit: s, source: "Touchline: an official may enter an act late, at the time it happened, up to 2 minutes of match time before now; the console stamps every other act at now"}
  applyDeadline: {value: 10, unit: s, source: "Touchline: the thesis bounds no apply-penalty obligation; 10 s keeps the 45 s removal (Table C.8) meaningful"}
  halfDuration: {value: 600, unit: s, source: "SPL rulebook: two halves of 10 minutes (the thesis's ClockState names half-game and end-game)"}
  fieldLength: {value: 9000, unit: mm, source: "SPL rulebook field (9 x 6 m, since 2013)"}
  fieldWidth: {value: 6000, unit: mm, source: "SPL rulebook field (9 x 6 m)"}
  lineWidth: {value: 50, unit: mm, source: "SPL rulebook field"}
  centreCircleDiameter: {value: 1500, unit: mm, source: "SPL rulebook field"}
  penaltyAreaLength: {value: 600, unit: mm, source: "SPL rulebook 2014 field: one box, the 'penalty area' of 600 x 2,200 mm"}
  penaltyAreaWidth: {value: 2200, unit: mm, source: "SPL rulebook 2014 field: one box, the 'penalty area' of 600 x 2,200 mm"}
  goalAreaLength: {value: 0, unit: mm, source: "SPL rulebook 2014 field: no goal area (it came with the field of 2020)"}
  goalAreaWidth: {value: 0, unit: mm, source: "SPL rulebook 2014 field: no goal area (it came with the field of 2020)"}
  penaltyMarkDistance: {value: 1300, unit: mm, source: "SPL rulebook field: from the goal line"}
  goalWidth: {value: 1500, unit: mm, source: "SPL rulebook field"}
  goalHeight: {value: 800, unit: mm, source: "SPL rulebook field"}
  goalDepth: {value: 500, unit: mm, source: "SPL rulebook field"}
  goalPostDiameter: {value: 100, unit: mm, source: "SPL rulebook field"}
  borderStrip: {value: 700, unit: mm, source: "SPL rulebook field: the carpet beyond the lines"}
  halfTimeBreak: {value: 10, unit: min, source: "SPL rulebook 2015: the half-time break lasts 10 minutes"}
  penaltyShootoutMax: {value: 10, unit: min, source: "SPL rulebook 2015: five penalty shots a team, at most one minute each"}
  overtimeHalfDuration: {value: 300, unit: s, source: "SPL rulebook 2015: overtime halves of 5 minutes (the GameController's secondary state 2)"}
  coachMessageVersion: {value: 3, unit: count, source: "SPLCoachMessage.h of the 2015 GameController: SPLC version 3, 81 bytes with a sequence number"}

identifiers:
  source: "3.2.2, OperA identifiers"
  sets:
    Agents: [a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11]
    Robots: [b1, b2, b3, b4, b5, b6]
    Humans: [h1, h2, h3, h4, h5]
    Players: [p1, p2, p3, p4, p5]
    FieldPlayers: [p2, p3, p4, p5]
    Roles_R: [goalkeeper, defender, attacker, coach]
    Roles_H: [h-ref, a-ref, GC-op, h-tm]
  agents_are: {a1: b1, a2: b2, a3: b3, a4: b4, a5: b5, a6: b6, a7: h1, a8: h2, a9: h3, a10: h4, a11: h5}
  players_are: "Players are the robots b1..b5 that play; b1 plays goalkeeper and b6 coach (3.2.2, footnote 2)"
  # Names that stand for roles in norms and scenes ("any member of the set", 3.1.3).
  role_sets:
    Robots: [goalkeeper, defender, attacker, coach]
    Players: [goalkeeper, defender, attacker]
    FieldPlayers: [attacker, defender]
    FP: [attacker, defender]
    Attackers: [attacker]
    Defenders: [defender]
    Goalkeepers: [goalkeeper]
    Coaches: [coach]
    Player: [goalkeeper, defender, attacker]
    Robot: [goalkeeper, defender, attacker, coach]
    Applicant: [h-tm]
    Reas: [goalkeeper, defender, attacker, coach, h-ref, a-ref, GC-op, h-tm]
  # Parties to scenes that are not roles of the society.
  outside:
    Opponent: "The opponent team's agents, not modelled in detail (3.2.2)"
    Opponents: "The opponent team's agents, not modelled in detail (3.2.2)"
    society: "Everyone in the match: the receiver of the referees' announcements (3.2.2, Communicative structure)"

coordination:
  type: RSCT
  name: Robot Soccer Coordination Type
  combines: [network, hierarchy]
  source: "3.2.1"
  description: >
    Mostly network (a team plays on mutual interest and trust), partly hierarchy (referees are obeyed and
    have the final say).
  relations:
    - type: network
      among: [goalkeeper, defender, attacker]
      axiom: "auth(r2, r1, request(r2, r1, γ)) ∧ auth(r1, r2, request(r1, r2, γ))"
      meaning: "players can request things of each other"
      source: "3.2.3, Dependencies: the RSCT definition"
    - type: hierarchy
      from: h-ref
      to: "*"
      axiom: "power(r1, r2, γ)"
      meaning: "the head referee has power over every other role"
      source: "3.2.3, Dependencies: the RSCT definition"
    - type: market
      from: h-tm
      to: h-ref
      axiom: "auth(r2, r1, request(r2, r1, γ))"
      meaning: "a human team member may request a pickup or a timeout of the head referee"
      source: "3.2.3, Dependencies: the RSCT definition"
  # What the text says of the relations in words, checked against the definition above.
  prose:
    - {type: network, between: [attacker, defender, goalkeeper], source: "3.2.3: 'a network dependency between the players with the roles Attacker, Defender and Goalkeeper'"}
    - {type: hierarchy, between: [h-ref], source: "3.2.3: 'a hierarchy dependency between the Head-Referee and all the other roles'"}
    - {type: market, between: [h-ref, a-ref], source: "3.2.3: 'a market dependency between the Head-Referee and Assistant-Referee roles'"}

facilitation_roles:
  source: "Table 3.1"
  opera_counterparts: "The network type's Gatekeeper, Notary and Monitor are represented as Head-Referee, Assistant-Referee and GameController-operator (3.2.2)"
  roles:
    - role: h-ref
      opera_role: Gatekeeper
      objectives: ["decide about violations and penalties", "decide about requests", "(keep shoot-out time)"]
      abstract_norms: ["obliged to inform the society about decisions", "allow Assistant-Referees to enter the field"]
    - role: a-ref
      opera_role: Notary
      objectives: ["apply decisions of the HReferee"]
      abstract_norms: ["obliged to apply"]
    - role: GC-op
      opera_role: Monitor
      objectives: ["manage clock", "inform Robots of RobotStates"]
      abstract_norms: ["obliged to keep the time of the game, time-outs etc."]

stakeholders:
  source: "Table 3.2"
  list:
    - name: RoboCup Staff
      objectives:
        - {objective: "ensuring quality of matches", dependencies: [Robots, Human-Teammembers]}
        - {objective: "ensuring rules are followed", dependencies: [Robots, Human-Teammembers]}
    - name: Robots
      objectives:
        - {objective: "score goals", dependencies: [other Robots, Human-Teammembers]}
        - {objective: "follow rules", dependencies: [Staff, Human-Teammembers]}
    - name: Human-TMs
      objectives:
        - {objective: "ensuring Robots function properly", dependencies: [Staff, Robots]}
        - {objective: "follow rules", dependencies: [Staff]}

ontology:
  source: "3.2.2, Domain Ontology; Appendix A (SPL domain ontology graph)"
  constants: [ball, field]
  predicates: ["Area/1", "isPartOf/2", "Ball/1"]
  categories:
    Area: [field]
    Ball: [ball]
    OwnArea: [ownHalf, ownPenaltyArea, ownGoalArea]
    OppArea: [oppHalf, oppPenaltyArea, oppGoalArea]
  # isPartOf(part, whole): transitive (3.2.2); the closure is computed, not written out.
  is_part_of:
    - [ownPenaltyArea, ownHalf]
    - [ownGoalArea, ownHalf]
    - [oppPenaltyArea, oppHalf]
    - [oppGoalArea, oppHalf]
    - [ownHalf, field]
    - [oppHalf, field]
  axioms:
    - "forall x in Areas: (isPartOf(x, OppArea) OR isPartOf(x, OwnArea)) = isPartOf(x, Field)"
    - "forall x in Areas: isPartOf(x, OppArea) = isPartOf(x, OppHalf)"
    - "forall x in Areas: isPartOf(x, OwnArea) = isPartOf(x, OwnHalf)"
  other_sets:
    Bodyparts: [head, arm, hand, leg, foot, torso]
    Positions: [center, returnPos, legalPos, supportPos, seatingPos, anyArea, ownGoal, oppGoal, goalnet, carpet]

sets:
  source: "Appendix B, the sets of the role tables"
  note: "All Msg-Requirements must be met; of the other sets one element holds per instance."
  ClockState: [timed-penalty-ended, timed-penalty-started, timed-penalty-10sec-left, half-game, end-game, "Minutes(0, 30)"]
  RobotState: [ready, set, playing, penalized, finished]
  GameSituation: [KickOff, ShootOut, GoalSaved, GoalScored, GameStuck, Stoppage, Violations]
  Violations: [Locomotion, BallHolding, Jamming, IllegalDefender, Pushing, ArmPlay, LeavingField, DamagingField, CoachMotion, Inactive]
  Request: ["pickup(Robots)", timeout]
  Penalty: [standardRemovalPenalty, pickup-removal-noreturn, disqualification]
  Stoppage: [globalGameStuck, localGameStuck, GoalScored]
  Msg-Requirements: [human-readable, noNumbers, "size(Msg, <= $msgMaxBytes)", "time-since-last-msg(Msg, >= $msgMinInterval)"]
  abbreviations:
    SRP: standardRemovalPenalty

roles:
  - id: coach
    name: Coach
    table: "B.1 (also Table 3.5)"
    kind: robot
    type: operational
    cardinality: {min: 1, max: 1, text: "1"}
    relation: "represents stakeholder Robots"
    objectives:
      - {id: o1, text: "messaged-tactics"}
      - {id: o2, text: "followed-rules"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        note: "assuming the coach knows the roles and formations of all players"
        items:
          - "forall p in Players: executed-plan-rec-module(p, role(p), t)"
          - "got-plan(p, plan)"
          - "got-tactic-list(plan, formation, Tactics)"
          - "decided-tactic(Tactics, tactic)"
          - "got-msg(tactic, msg)"
          - "message-sent(coach, GC-op, msg)"
          - "wait($msgMinInterval)"
      - id: "Πo1'"
        of: o1
        note: "assuming the coach first maps plans to roles"
        items:
          - "forall p in Players: executed-plan-rec-module(p, t)"
          - "got-role-map(plan(p), role(p))"
          - "got-formation-map(role(p), Formations)"
          - "got-team-tactics(formation, TeamTactics)"
          - "decided-tactic(TeamTactics, tactic)"
          - "got-msg(tactic, msg)"
          - "message-sent(coach, GC-op, msg)"
          - "wait($msgMinInterval)"
    rights:
      - "message-via-GC-op"
      - "decide-tactic(coach, Tactics)"
    norms:
      - "PROHIBITED(coach, move(NOT (head AND arms)))"
      - "PROHIBITED(coach, communicate(coach, Robots, direct))"
      - "PERMITTED(coach, have-clothes(anyColor, anyPattern))"
      - "OBLIGED(coach, meet-msg-requirements(Msg, [Msg-Requirements]))"
    dependencies:
      - {objective: message-tactics, depends_on: [GC-op]}
      - {objective: follow-rules, depends_on: [h-ref]}

  - id: goalkeeper
    name: Goalkeeper
    table: "B.2 (formal: B.9)"
    kind: robot
    type: operational
    cardinality: {min: 1, max: 1, text: "1"}
    relation: "Robots"
    objectives:
      - {id: o1, text: "defended-goal(ownGoal)"}
      - {id: o2, text: "followed-rules"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        items:
          - "in(goalkeeper, ownPenaltyArea OR ownGoalArea)"
          - "adaptedPosition(ownPos, ballPos, estimatedBallPos)"
    rights:
      - "in(goalkeeper, ownPenaltyArea)"
      - "in(goalkeeper, ownGoalArea)"
      - "hold(goalkeeper, Ball)"
    norms:
      - "OBLIGED(goalkeeper, have-clothes(teamColor, teamPattern))"
      - "IF DONE(goalkeeper, receive(goalkeeper, coach, Msg)) THEN OBLIGED(goalkeeper, apply(Msg))"
      - "forall i in Reas: IF DONE(i, in(Ball, ownPenaltyArea)) AND DONE(goalkeeper, in(goalkeeper, ownPenaltyArea)) THEN PERMITTED(goalkeeper, hold(ball, < $ballHoldingMax))"
      - "PROHIBITED(goalkeeper, move(goalkeeper, NOT (bipedal AND human-like)))"
    dependencies:
      - {objective: defend-goal, depends_on: [FP, Opponents]}
      - {objective: follow-rules, depends_on: [h-ref]}

  - id: attacker
    name: Attacker
    table: "B.3"
    kind: robot
    type: operational
    cardinality: {min: 0, max: 3, text: "4 - x", complement_of: defender, together: 4}
    relation: "Robots"
    note: "The default attack sub-objective corresponds to the 'dribble' state of Edinferno's striker."
    objectives:
      - {id: o1, text: "scored-goal(attacker, oppGoal)"}
      - {id: o2, text: "helped(attacker, FieldPlayers)"}
      - {id: o3, text: "followed-rules"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        items:
          - "gained-ballPossession(Attacker, Ball)"
          - "executed-default-attack(direction(oppGoal), velocity(fast))"
          - "avoided-collision(attacker, Players AND Opponents)"
          - "is-near(attacker, oppPenaltyArea)"
          - "kicked(attacker, Ball, oppGoal)"
      - id: "Πo2"
        of: o2
        items:
          - "exists f in FP: is-near(f, Ball)"
          - "is-near(attacker, Opponent)"
          - "blocked-player(attacker, Opponent)"
    rights: []
    norms:
      - "OBLIGED(attacker, have-clothes(teamColor, teamPattern))"
      - "IF DONE(attacker, receive(attacker, coach, Msg)) THEN OBLIGED(attacker, apply(Msg))"
      - "IF DONE(goalkeeper, in(goalkeeper, ownPenaltyArea)) THEN PROHIBITED(attacker, in(attacker, ownPenaltyArea))"
      - "forall p in Players: IF DONE(p, NOT in(p, ownPenaltyArea)) THEN PERMITTED(attacker, in(attacker, ownPenaltyArea))"
      - "PROHIBITED(attacker, hold(Ball, >= 0s))"
      - "PROHIBITED(attacker, move(attacker, NOT (bipedal AND human-like)))"
      - "PROHIBITED(attacker, damage(Field))"
      - "PROHIBITED(attacker, leave(Field))"
      - "PROHIBITED(attacker, push(attacker, Players OR Opponents))"
    dependencies:
      - {objective: score-goal, depends_on: [FP, Opponents]}
      - {objective: help-FP, depends_on: [FP, Opponents]}
      - {objective: follow-rules, depends_on: [h-ref]}

  - id: defender
    name: Defender
    table: "B.4"
    kind: robot
    type: operational
    cardinality: {min: 1, max: 4, text: "1 <= x <= 4"}
    relation: "Robots"
    note: "One field player (defender or attacker) may defend the goal from ownPenaltyArea iff otherwise the area would be empty."
    objectives:
      - {id: o1, text: "helped-defend-goal(defender, ownGoal)"}
      - {id: o2, text: "blocked-player(defender, Opponents)"}
      - {id: o3, text: "followed-rules"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        items:
          - "is-near(defender, ownPenaltyArea)"
          - "gained-ballPossession(defender, Ball)"
          - "blocked-player(defender, Opponents)"
    rights: []
    norms:
      - "OBLIGED(defender, have-clothes(teamColor, teamPattern))"
      - "IF DONE(defender, receive(defender, coach, Msg)) THEN OBLIGED(defender, apply(Msg))"
      - "IF DONE(goalkeeper, in(goalkeeper, ownPenaltyArea)) THEN PROHIBITED(defender, in(defender, ownPenaltyArea))"
      - "forall p in Players: IF DONE(p, NOT in(p, ownPenaltyArea)) THEN PERMITTED(defender, in(defender, ownPenaltyArea))"
      - "PROHIBITED(defender, hold(Ball, >= 0s))"
      - "PROHIBITED(defender, move(defender, NOT (bipedal AND human-like)))"
      - "PROHIBITED(defender, damage(Field))"
      - "PROHIBITED(defender, leave(Field))"
      - "PROHIBITED(defender, push(defender, Players OR Opponents))"
    dependencies:
      - {objective: help-defend-goal, depends_on: [Players, Opponents]}
      - {objective: block-player, depends_on: [FP, Opponents]}
      - {objective: follow-rules, depends_on: [h-ref]}

  - id: h-tm
    name: Human-Teammember
    table: "B.5"
    kind: human
    type: operational
    cardinality: {min: 1, max: null, text: ">= 1"}
    relation: "Human-TM"
    objectives:
      - {id: o1, text: "maintained-robots"}
      - {id: o2, text: "followed-rules"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        items:
          - "forall b in Robots: check(b, broken(b) OR penalized(b) OR inactive(b))"
          - "request(h-tm, h-ref, pickup(b))"
          - "repair(h-tm, b)"
    rights:
      - "forfeit"
      - "request(h-tm, h-ref, TimeOut)"
      - "request(h-tm, h-ref, pickup(Robots))"
    norms:
      - "OBLIGED(h-tm, finish(TimeOut, < $timeoutMax))"
      - "IF DONE(h-ref, decide-stoppage(Stoppage, begin)) AND NOT DONE(h-tm, request(h-tm, h-ref, TimeOut)) THEN PERMITTED(h-tm, request(h-tm, h-ref, TimeOut))"
      - "IF DONE(h-tm, finish(h-tm, TimeOut, <= $timeoutMax)) OR DONE(h-ref, inform(h-ref, society, decide-stoppage(Stoppage, end))) THEN OBLIGED(h-tm, ready-to-play(r, <= $readyToPlayMax))"
      - "forall b in Robots: IF robotState(b, 'playing') THEN [PROHIBITED(h-tm, communicate(h-tm, b, {wireless, acoustic, visual})) AND PROHIBITED(h-tm, touches(h-tm, b))]"
      - "PERMITTED(h-tm, request(h-tm, h-ref, pickup(Robots)))"
    dependencies:
      - {objective: maintain-robots, depends_on: [Robots, h-ref, a-ref]}

  - id: a-ref
    name: Assistant-Referee
    table: "B.6"
    kind: human
    type: institutional
    cardinality: {min: 2, max: 2, text: "2"}
    relation: "Staff"
    objectives:
      - {id: o1, text: "apply-request(Applicant, Request)"}
      - {id: o2, text: "apply-penalty(Robots, Penalty)"}
    sub_objectives: []
    rights:
      - "handle-robots"
      - "place(a-ref, Robots OR Ball, Pos OR Area)"
    norms:
      - "IF DONE(h-ref, request(h-ref, a-ref, apply-request(Applicant, Request))) THEN OBLIGED(a-ref, apply-request(Applicant, Request))"
      - "IF DONE(h-ref, request(h-ref, a-ref, apply-penalty(Robots, Penalty))) THEN OBLIGED(a-ref, apply-penalty(Robots, Penalty))"
      - "OBLIGED(h-ref, have-clothes({black, blue}, noPattern))"
    dependencies:
      - {objective: apply-requests, depends_on: [h-ref]}
      - {objective: apply-penalties, depends_on: [h-ref, Robots]}

  - id: h-ref
    name: Head-Referee
    table: "B.7"
    kind: human
    type: institutional
    cardinality: {min: 1, max: 1, text: "1"}
    relation: "Staff"
    note: "Applicant usually is a Human-Teammember. The same norms apply for own and opponent team."
    objectives:
      - {id: o1, text: "handle(robot-acceptance(Robots, {removal, return}))"}
      - {id: o2, text: "handle(penalty-decision(Robots, Violation, Penalty))"}
      - {id: o3, text: "handle(request-decision(Applicant, Request, {accept, reject}))"}
      - {id: o4, text: "keep-time(shootout-time)"}
    sub_objectives:
      - id: "Πo2"
        of: o2
        items:
          - "forall b in Robots: checked(b, Violation)"
          - "decided-penalty(b, Violation, Penalty)"
          - "informed(h-ref, society, Decision)"
          - "requested(h-ref, a-ref, apply-penalty(b, Penalty))"
      - id: "Πo3"
        of: o3
        items:
          - "received(h-ref, Applicant, Request)"
          - "decided-request(Applicant, Request, {accept, reject})"
          - "informed(h-ref, society, Decision)"
          - "requested(h-ref, a-ref, apply-request(Applicant, Request))"
    rights:
      - "decide-penalty"
      - "decide-request"
      - "decide-stoppage(Stoppage, {begin, end})"
    norms:
      - "IF DONE(h-ref, decide-penalty(Robots, Violation, Penalty)) THEN OBLIGED(h-ref, inform(h-ref, society, decide-penalty(Robots, Violation, Penalty)) AND request(h-ref, a-ref, apply-penalty(Robots, Penalty)))"
      - "IF DONE(Applicant, request(Applicant, h-ref, Request)) THEN OBLIGED(h-ref, decide-request(Applicant, Request, Decision))"
      - "IF DONE(h-ref, decide-request(Applicant, Request, Decision)) THEN OBLIGED(h-ref, inform(h-ref, society, decide-request(Applicant, Request, Decision)))"
      - "IF DONE(h-ref, decide-request(Applicant, Request, 'accept')) THEN OBLIGED(h-ref, request(h-ref, a-ref, apply-request(Applicant, Request)))"
      - "IF DONE(h-ref, decide-stoppage(Stoppage, {begin, end})) THEN OBLIGED(h-ref, inform(h-ref, society, decide-stoppage(Stoppage, {begin, end})))"
      - "OBLIGED(h-ref, inform(h-ref, society, gameSituation(GameSituation)))"
      - "OBLIGED(h-ref, keep-time(shootout-time))"
      - "OBLIGED(h-ref, have-clothes({black, blue}, noPattern))"
    dependencies:
      - {objective: penalty-decisions, depends_on: [Robots]}
      - {objective: request-decisions, depends_on: [h-tm]}
      - {objective: keep-shootout-time, depends_on: []}
      - {objective: robot-acceptance, depends_on: [Robots]}

  - id: GC-op
    name: GameController-operator
    table: "B.8"
    kind: human
    type: institutional
    cardinality: {min: 1, max: 1, text: "1"}
    relation: "Staff"
    note: "Can be enacted by a human team member who is not enacting the Human-Teammember role; the role is a staff role (3.2.2)."
    objectives:
      - {id: o1, text: "manage-game-clock"}
      - {id: o2, text: "handle(communication(RobotState, Robots))"}
      - {id: o3, text: "handle(communication(Coach-Message, Players))"}
    sub_objectives:
      - id: "Πo1"
        of: o1
        items:
          - "adjusted-clock(ClockState)"
          - "informed(GC-op, society, ClockState)"
      - id: "Πo2"
        of: o2
        items:
          - "informed(h-ref, society, RobotState)"
          - "adjusted-RobotState(RobotState)"
          - "informed(GC-op, Robots, RobotState)"
      - id: "Πo3"
        of: o3
        items:
          - "check-coach-message(Msg, [Msg-Requirements])"
          - "[forall p in Players: inform(GC-op, p, Msg)] OR drop(GC-op, Msg)"
    rights:
      - "check-coach-message"
      - "adjust-clock"
    norms:
      - "IF DONE(GC-op, check-coach-message(Msg, [Msg-Requirements])) AND [Msg-Requirements] = true THEN OBLIGED(GC-op, inform(GC-op, Players, Msg) AND display(GC-op, Msg))"
      - "IF DONE(GC-op, check-coach-message(Msg, [Msg-Requirements])) AND [Msg-Requirements] = false THEN OBLIGED(GC-op, drop(GC-op, Msg))"
      - "OBLIGED(GC-op, check-coach-message(Msg, [Msg-Requirements]))"
      - "OBLIGED(GC-op, inform(GC-op, Robots, RobotState))"
      - "IF DONE(h-ref, inform(h-ref, society, robotState('playing', >= $ballInPlayAfter))) THEN OBLIGED(GC-op, inform(GC-op, h-ref, ball-in-play))"
      - "OBLIGED(GC-op, adjust-clock(ClockState))"
      - "OBLIGED(GC-op, inform(GC-op, society, clockState(ClockState)))"
      - "OBLIGED(GC-op, count-aloud(last($countAloudLast), {half-game, end-game}))"
    dependencies:
      - {objective: manage-gameclock, depends_on: []}
      - {objective: communicate-robotstates, depends_on: [h-ref, Robots]}
      - {objective: communicate-coach-message, depends_on: [coach, Players]}

groups:
  - id: FP
    name: Field Player
    table: "3.6"
    roles: [attacker, defender]
    note: "Field players play attacker or defender, never goalkeeper or coach (3.2.3, Groups)."
    norms:
      - "PROHIBITED(FP, hold(ball, >= 0s))"
      - "PROHIBITED(FP, move(NOT (bipedal AND human-like)))"
      - "PROHIBITED(FP, damage(field) OR leave(field))"
      - "PROHIBITED(FP, push(Opponent))"
      - "OBLIGED(FP, have-clothes(teamColor, teamPattern))"
      - "IF is-in(goalkeeper, ownPenaltyArea) THEN PROHIBITED(FP, is-in(ownPenaltyArea))"

# Figure 3.2 draws Table 3.3's dependencies among roles, leaving out those on the opponents and these:
dependency_graph:
  source: "Figure 3.2 and its text (3.2.3, Dependencies)"
  omitted_objectives:
    defend-goal: "depends on the Opponents and their actions, which are not modelled"
    block-player: "depends on the Opponents and their actions, which are not modelled"
    score-goal: "depends on the Opponents and their actions, which are not modelled"
    keep-shootout-time: "facilitation objective left out to keep the graph readable"
    manage-gameclock: "facilitation objective left out to keep the graph readable"

scenes:
  - id: penalty-decision
    table: "Appendix C, Structure 1 (instance: Table 3.8)"
    description: "A norm violation occurred; the h-ref decides a penalty."
    overview: {roles: [h-ref, r], connected_to: [follow-rules, apply-penalty], source: "Table 3.7"}
    roles:
      - {role: h-ref, count: "1"}
      - {role: Robots, count: ">= 1"}
      - {role: a-ref, count: "1"}
    bindings: "forall b in Robots; forall n in NormLibrary; exists n1 in NormLibrary"
    results:
      - {id: r1, text: "DONE(h-ref, decide-penalty(h-ref, Robot, Violation, Penalty))"}
      - {id: r2, text: "DONE(h-ref, request(h-ref, a-ref, apply-penalty(Robot, Penalty)))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(h-ref, check(h-ref, b, follow-rules(b, n))) AND DONE(b, NOT follow-rules(b, n1))"}
      - {id: l2, label: "λ2", text: "DONE(h-ref, decide-penalty(b, Violation(b, n1), Penalty))"}
      - {id: l3, label: "λ3", text: "DONE(h-ref, request(h-ref, a-ref, apply-penalty(b, Penalty)))"}
    pattern: "l1 BEFORE l2 BEFORE l3"
    pattern_source: "Figure 3.3: λ1 ≤ λ2 ≤ λ3"
    norms:
      - "IF decide-penalty(Robots, Violation, Penalty) THEN OBLIGED(h-ref, [inform(h-ref, society, decide-penalty(Robots, Violation, Penalty)) AND request(h-ref, a-ref, apply-penalty(Robots, Penalty))])"
    example:
      table: "3.8"
      description: "The Pushing norm is violated by robot b; the h-ref decides the penalty (SRP)."
      roles: ["h-ref(1)", "r(1)", "a-ref(1)"]
      results:
        - "DONE(h-ref, decide-penalty(h-ref, b, viol(b, pushing), standardRemovalPenalty))"
        - "DONE(h-ref, request(h-ref, a-ref, apply-penalty(b, standardRemovalPenalty)))"

  - id: apply-penalty
    table: "Appendix C, Structure 1"
    description: "After an h-ref penalty decision, the a-ref applies the decision."
    overview: {roles: [a-ref, h-ref, r], connected_to: [penalty-decision], source: "Table 3.7"}
    roles:
      - {role: h-ref, count: "1"}
      - {role: a-ref, count: "1"}
      - {role: Robots, count: ">= 1"}
    bindings: "forall b in Robots; forall p in Penalties"
    results:
      - {id: r1, text: "DONE(a-ref, apply-penalty(Robots, Penalty))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(h-ref, request(h-ref, a-ref, apply-penalty(b, p)))"}
      - {id: l2, label: "λ2", text: "DONE(a-ref, apply-penalty(b, p))"}
    pattern: "l1 BEFORE l2"
    norms:
      - "IF DONE(h-ref, request(h-ref, a-ref, apply-penalty(Robots, Penalty))) THEN OBLIGED(a-ref, apply-penalty(Robots, Penalty))"

  - id: maintain-robots
    table: "C.1"
    description: "A robot needs to be repaired; the h-tm requests a pickup. Repairing happens only after the request-decision and apply-request scenes."
    overview: {roles: [h-tm, r], connected_to: [request-decision], source: "Table 3.7"}
    roles:
      - {role: h-tm, count: "1"}
      - {role: Robots, count: ">= 1"}
      - {role: h-ref, count: "1"}
    bindings: "forall b in Robots: broken(b) OR penalized(b) OR inactive(b)"
    results:
      - {id: r1, text: "DONE(h-tm, request(h-tm, h-ref, pickup(Robots)))"}
      - {id: r2, text: "DONE(h-tm, repair(h-tm, Robots))"}
    landmarks:
      - {id: l1, label: "λ1", always: true, text: "DONE(h-tm, check(b, broken(b) OR penalized(b) OR inactive(b)))"}
      - {id: l2, label: "λ2", text: "DONE(h-tm, request(h-tm, h-ref, pickup(b)))"}
      - {id: l3, label: "λ3", text: "DONE(h-ref, decide-request(h-tm, pickup(b), 'accept'))"}
      - {id: l4, label: "λ4", text: "DONE(h-tm, repair(h-tm, b))"}
      - {id: l5, label: "λ5", text: "DONE(h-ref, decide-request(h-tm, pickup(b), 'reject'))"}
    pattern: "l1 AND l2 BEFORE (l3 BEFORE l4) OR l5"
    norms:
      - "PERMITTED(h-tm, request(h-tm, h-ref, pickup(Robots)))"
      - "FORBIDDEN(h-tm, interfere(h-tm, Robots))"
      - "IF DONE(h-tm, request(h-tm, h-ref, Request)) THEN OBLIGED(h-ref, decide-request(h-tm, Request, {accept, reject}))"

  - id: request-decision
    table: "C.2"
    description: "A request is made; the h-ref decides whether to accept it, informs the society, and if he accepts, has the a-ref handle it."
    overview: {roles: [h-ref, h-tm], connected_to: [maintain-robots, apply-request], source: "Table 3.7"}
    roles:
      - {role: h-tm, count: "1"}
      - {role: h-ref, count: "1"}
    bindings: "exists b in Robots"
    results:
      - {id: r1, text: "DONE(h-ref, decide-request(h-tm, pickup(Robots), {accept, reject}))"}
      - {id: r2, when: "accept", text: "DONE(h-ref, request(h-ref, a-ref, apply-request(Applicant, Request)))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(h-tm, request(h-tm, h-ref, pickup(b)))"}
      - {id: l2, label: "λ2", text: "DONE(h-ref, decide-request(h-tm, pickup(b), 'accept'))"}
      - {id: l3, label: "λ3", text: "DONE(h-ref, request(h-ref, a-ref, apply-request(h-tm, pickup(b))))"}
      - {id: l4, label: "λ4", text: "DONE(h-ref, inform(h-ref, society, decide-request(h-tm, pickup(b), 'accept')))"}
      - {id: l5, label: "λ5", text: "DONE(h-ref, decide-request(h-tm, pickup(b), 'reject'))"}
      - {id: l6, label: "λ6", text: "DONE(h-ref, inform(h-ref, society, decide-request(h-tm, pickup(b), 'reject')))"}
    pattern: "l1 BEFORE (l2 BEFORE l3 AND l4) OR (l5 AND l6)"
    norms:
      - "IF DONE(h-ref, decide-request(Applicant, Request, 'accept')) THEN OBLIGED(h-ref, request(h-ref, a-ref, apply-request(Applicant, Request)))"
      - "IF DONE(h-ref, decide-request(Applicant, Request, Decision)) THEN OBLIGED(h-ref, inform(h-ref, society, decide-request(Applicant, Request, Decision)))"
      - "IF DONE(Applicant, request(Applicant, h-ref, Request)) THEN OBLIGED(h-ref, decide-request(Applicant, Request, Decision))"

  - id: apply-request
    table: "C.3"
    description: "The h-ref accepted a (pickup) request and asks an a-ref to handle it."
    overview: {roles: [a-ref, h-ref, r], connected_to: [request-decision, maintain-robots], source: "Table 3.7"}
    roles:
      - {role: h-ref, count: "1"}
      - {role: a-ref, count: "1"}
      - {role: Robots, count: ">= 1"}
    bindings: "exists b in Robots"
    results:
      - {id: r1, text: "DONE(a-ref, apply-request(h-tm, pickup(Robots)))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(h-ref, request(h-ref, a-ref, apply-request(h-tm, pickup(b))))"}
      - {id: l2, label: "λ2", text: "DONE(a-ref, apply-request(h-tm, pickup(b)))"}
    pattern: "l1 BEFORE l2"
    norms:
      - "IF DONE(h-ref, request(h-ref, a-ref, apply-request(h-tm, pickup(Robots)))) THEN OBLIGED(a-ref, apply-request(h-tm, pickup(Robots)))"
      - "IF DONE(h-ref, decide-request(Applicant, Request, 'accept')) THEN OBLIGED(h-ref, request(h-ref, a-ref, apply-request(Applicant, Request)))"

  - id: message-tactics
    table: "C.4"
    description: "The coach executes plan recognition, decides which tactic tip to give, and sends the message through the GC-op."
    overview: {roles: [coach, Players, GC-op], connected_to: [communicate-coach-message, follow-rules], source: "Table 3.7"}
    roles:
      - {role: coach, count: "1"}
      - {role: GC-op, count: "1"}
      - {role: Players, count: ">= 1"}
    bindings: "forall p in Players"
    results:
      - id: r1
        text: "DONE(coach, send-message(coach, GC-op, Msg))"
        corresponds_to: {role: coach, item: "message-sent(coach, GC-op, msg)", source: "Table 3.5, Πo1 and Πo1'"}
    landmarks:
      - {id: l1, label: "λ1 (r1)", text: "DONE(coach, execute-plan-rec-module(p, role(p), t)) AND DONE(coach, get-plan(p, plan))"}
      - {id: l2, label: "λ2 (r1)", text: "DONE(coach, decide-tactic(Tactics, tactic)) AND DONE(coach, get-msg(tactic, msg))"}
      - {id: l1b, label: "λ1 (r1')", text: "DONE(coach, execute-plan-rec-module(p, t)) AND DONE(coach, get-role-map(plan(p), role(p))) AND DONE(coach, get-formation-map(role(p), Formations)) AND DONE(coach, get-team-tactics(formation, TeamTactics))"}
      - {id: l2b, label: "λ2 (r1')", text: "DONE(coach, decide-tactic(TeamTactics, tactic)) AND DONE(coach, get-msg(tactic, msg))"}
      - {id: l3, label: "λ3", text: "DONE(coach, send-message(coach, GC-op, msg))"}
    pattern: "((l1 BEFORE l2) OR (l1b BEFORE l2b)) BEFORE l3"
    pattern_source: "Table C.4: patterns r1 and r1' (two alternatives)"
    norms:
      - "PROHIBITED(coach, communicate(coach, Robots, direct, {wireless, acoustic, visual}))"
      - "OBLIGED(coach, meet-msg-requirements(Msg, [Msg-Requirements]))"
      - "OBLIGED(GC-op, check-coach-message(Msg, [Msg-Requirements]))"

  - id: communicate-coach-message
    alias: "communication(CoachMsg, Players)"
    table: "C.5"
    description: "The GC-op receives a coach message and decides whether or not to forward it to the players."
    overview: {roles: [GC-op, Players, coach], connected_to: [message-tactics], source: "Table 3.7"}
    realises: {role: GC-op, objective: o3, source: "Table 3.7 names this scene communication(CoachMsg, Players): GC-op's o3 handle(communication(Coach-Message, Players))"}
    roles:
      - {role: GC-op, count: "1"}
      - {role: coach, count: "1"}
      - {role: Players, count: ">= 1"}
    bindings: "forall m = coach-message"
    results:
      - {id: r1, text: "DONE(GC-op, inform(GC-op, Players, Msg)) AND DONE(GC-op, display(GC-op, Msg))"}
      - {id: "r1'", text: "DONE(GC-op, drop(GC-op, Msg))"}
    landmarks:
      - {id: l1, label: "λ1 (r1)", text: "DONE(GC-op, check-coach-message(GC-op, m, [Msg-Requirements])) AND [Msg-Requirements] = true"}
      - {id: l2, label: "λ2 (r1)", text: "DONE(GC-op, inform(GC-op, Players, m))"}
      - {id: l3, label: "λ3 (r1)", text: "DONE(GC-op, display(GC-op, m))"}
      - {id: l4, label: "λ1 (r1')", text: "DONE(GC-op, check-coach-message(GC-op, m, [Msg-Requirements])) AND [Msg-Requirements] = false"}
      - {id: l5, label: "λ2 (r1')", text: "DONE(GC-op, drop(GC-op, m))"}
    pattern: "(l1 BEFORE l2 AND l3) OR (l4 BEFORE l5)"
    norms:
      - "OBLIGED(GC-op, check-coach-message(Msg, [Msg-Requirements]))"
      - "IF DONE(GC-op, check-coach-message(Msg, [Msg-Requirements])) AND [Msg-Requirements] = true THEN OBLIGED(GC-op, inform(GC-op, Players, Msg) AND display(GC-op, Msg))"
      - "IF DONE(GC-op, check-coach-message(Msg, [Msg-Requirements])) AND [Msg-Requirements] = false THEN OBLIGED(GC-op, drop(GC-op, Msg))"

  - id: help-FP
    alias: "help(FP)"
    table: "C.6 (also Table 3.9)"
    description: "Conceptual: two attackers, one has the ball, the other supports or blocks an opponent."
    overview: {roles: [a, d], connected_to: [score-goal, block-player], source: "Table 3.7"}
    roles:
      - {role: Attackers, count: "2"}
    bindings: "exists a1 in Attackers; exists a2 in Attackers"
    results:
      - {id: r1, text: "DONE(Attackers, help(Attackers, FieldPlayers))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(a1, gain-ballPossession(a1, ball))"}
      - {id: l2, label: "λ2", text: "DONE(a2, walk(a2, supportPos(a1)))"}
      - {id: l3, label: "λ3", text: "DONE(a2, is-near(a2, Opponent)) AND DONE(a2, block-player(a2, Opponent))"}
    pattern: "l1 BEFORE (l2 OR l3)"
    pattern_source: "Figure 3.4: λ1 ≤ (λ2 ∨ λ3)"
    norms_of_roles: [attacker]
    norms: []

  - id: kick-off
    alias: "gameSituation(KickOff, KickOffTeam)"
    special: true
    table: "C.7"
    description: "(Re)start of the game: initial, at half time, or when the h-ref decides an intermediate kick-off."
    roles:
      - {role: Players, count: "5"}
      - {role: Opponents, count: "5"}
      - {role: GC-op, count: "1"}
      - {role: a-ref, count: "<= 2"}
      - {role: h-ref, count: "1"}
    bindings: "forall s in {Players, Opponents}"
    results:
      - {id: r1, text: "forall s in {Players, Opponents}: DONE(GC-op, inform(GC-op, s, 'playing'))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(GC-op, inform(GC-op, s, 'ready')) AND DONE(s, walk(s, legalPos(s, ownHalf, <= $kickoffReadyMax)))"}
      - {id: l2, label: "λ2", text: "DONE(GC-op, inform(GC-op, s, 'set')) AND DONE(s, NOT walk(s, pos)) AND DONE(a-ref, place(a-ref, ball, center))"}
      - {id: l3, label: "λ3", text: "DONE(h-ref, inform(h-ref, society, gameSituation(KickOff))) AND DONE(GC-op, inform(GC-op, s, 'playing'))"}
    pattern: "l1 BEFORE l2 BEFORE l3"
    norms:
      - "OBLIGED(GC-op, inform(GC-op, Robots, RobotState))"
      - "IF DONE(h-ref, inform(h-ref, society, robotState('playing', >= $ballInPlayAfter))) THEN OBLIGED(GC-op, inform(GC-op, h-ref, ball-in-play))"
      - "OBLIGED(h-ref, inform(h-ref, society, gameSituation(GameSituation)))"

  - id: standard-removal-penalty
    alias: "SRP"
    special: true
    table: "C.8"
    description: "A robot violated a norm and the h-ref decides the standard removal penalty: the robot leaves the field for 45 s and returns at its position of the penalty, on its own half, facing the opposite sideline."
    roles:
      - {role: h-ref, count: "1"}
      - {role: a-ref, count: "1"}
      - {role: GC-op, count: "1"}
      - {role: Player, count: "1"}
    bindings: "exists p in Players"
    results:
      - {id: r1, text: "DONE(a-ref, apply-penalty(Player, standardRemovalPenalty))"}
    landmarks:
      - {id: l1, label: "λ1", text: "DONE(h-ref, decide-penalty(h-ref, p, Violation, standardRemovalPenalty)) AND DONE(h-ref, request(h-ref, a-ref, apply-penalty(p, standardRemovalPenalty)))"}
      - {id: l2, label: "λ2", text: "DONE(a-ref, apply-penalty(p, standardRemovalPenalty)) AND DONE(GC-op, inform(GC-op, p, 'penalized')) AND DONE(GC-op, adjust-clock(timed-penalty-started, 0sec))"}
      - {id: l3, label: "λ3", text: "DONE(GC-op, adjust-clock(timed-penalty-10sec-left, $srpWarningAt)) AND DONE(GC-op, inform(GC-op, society, clockState(timed-penalty-10sec-left, $srpWarningAt)))"}
      - {id: l4, label: "λ4", text: "DONE(GC-op, adjust-clock(timed-penalty-ended, $srpDuration)) AND DONE(GC-op, inform(GC-op, society, clockState(timed-penalty-ended, $srpDuration))) AND DONE(a-ref, place(a-ref, p, returnPos))"}
    pattern: "l1 BEFORE l2 BEFORE l3 BEFORE l4"
    norms:
      - "OBLIGED(GC-op, adjust-clock(ClockState))"
      - "OBLIGED(GC-op, inform(GC-op, society, clockState(ClockState)))"
      - "OBLIGED(GC-op, inform(GC-op, Robots, RobotState))"
      - "IF DONE(h-ref, request(h-ref, a-ref, apply-penalty(Robots, Penalty))) THEN OBLIGED(a-ref, apply-penalty(Robots, Penalty))"

  # Table 3.7 lists these scenes with no script: they depend on agent design (3.2.3).
  - id: help-defend-goal
    overview: {roles: [d, goalkeeper, a], connected_to: [defend-goal, block-player], source: "Table 3.7"}
  - id: block-player
    overview: {roles: [d, a, Opponent], connected_to: [help-defend-goal, score-goal], source: "Table 3.7"}
  - id: score-goal
    overview: {roles: [a, Opponent], connected_to: [block-player, help-FP], source: "Table 3.7"}
  - id: defend-goal
    overview: {roles: [goalkeeper, a, d], connected_to: [help-defend-goal, block-player], source: "Table 3.7"}

# Table 3.7's role letters: a = an attacker, d = a defender, r = a robot; at least one enacts the scene.
scene_role_letters: {a: attacker, d: defender, r: Robots}

structures:
  source: "3.2.3, Connections, Transitions, Evolution; Figure 3.5"
  list:
    - id: penalties
      source: "Appendix C, Structure 1"
      scenes: [penalty-decision, apply-penalty, standard-removal-penalty]
      connections: [[penalty-decision, apply-penalty]]
      transitions:
        - {from: [apply-penalty], to: [standard-removal-penalty], when: "the penalty is the standard removal penalty"}
    - id: requests
      source: "Appendix C, Structure 2; Figure 3.5"
      scenes: [maintain-robots, request-decision, apply-request]
      connections: [[maintain-robots, request-decision]]
      transitions:
        - {from: [request-decision], to: [apply-request, continue], when: "accept: the request is applied; reject: the game continues"}
    - id: coach-communication
      source: "Appendix C, Structure 3; 3.2.3 (st(message-tactics, communicate-coach-message))"
      scenes: [message-tactics, communicate-coach-message]
      connections: [[message-tactics, communicate-coach-message]]

role_evolution:
  source: "3.2.3 and 3.3.4"
  switchable: [goalkeeper, defender, attacker]
  fixed: [coach, h-ref, a-ref, GC-op, h-tm]
  deciders: [dynamic-role-switching, coach]
  note: "Role switching happens only between players, by utility-based dynamic assignment or by the coach (3.2.3); the human roles and the coach never evolve during a match (3.3.4)."

formations:
  - id: offensive
    source: "3.3.4: an initial formation of mainly attackers"
    contracts: {b1: goalkeeper, b2: defender, b3: attacker, b4: attacker, b5: attacker, b6: coach, h1: h-ref, h2: a-ref, h3: a-ref, h4: GC-op, h5: h-tm}
  - id: defensive
    source: "Touchline: the thesis names only the offensive formation; this one turns it around (mainly defenders)"
    contracts: {b1: goalkeeper, b2: defender, b3: defender, b4: defender, b5: attacker, b6: coach, h1: h-ref, h2: a-ref, h3: a-ref, h4: GC-op, h5: h-tm}

social_contract_example:
  source: "3.3.4"
  agent: h4
  role: GC-op
  clauses: ["IF clockState(half-game) THEN PERMITTED(h4, leave-match)"]

interaction_contract_example:
  source: "3.4.2; protocol P1 in Appendix E"
  parties: {b6: coach, h4: GC-op, b3: attacker}
  scene: message-tactics
  clauses: []
  protocol: P1

protocols:
  - id: P1
    source: "Appendix E, Figure E.1 (a UML diagram; its steps follow Tables C.4 and C.5)"
    scenes: [message-tactics, communicate-coach-message]
    steps:
      - {from: coach, to: coach, act: "decide-tactic(Tactics, tactic)"}
      - {from: coach, to: GC-op, act: "send-message(coach, GC-op, Msg)"}
      - {from: GC-op, to: GC-op, act: "check-coach-message(GC-op, Msg, [Msg-Requirements])"}
      - {from: GC-op, to: Players, act: "inform(GC-op, Players, Msg)", when: "[Msg-Requirements] = true"}
      - {from: GC-op, to: society, act: "display(GC-op, Msg)", when: "[Msg-Requirements] = true"}
      - {from: GC-op, to: GC-op, act: "drop(GC-op, Msg)", when: "[Msg-Requirements] = false"}

norm_analysis:
  source: "Table 3.4"
  list:
    - id: coach-message
      description: "Coach wants to send a message to the players"
      responsibilities: {initiation: [coach], action: [coach, GC-op]}
      resources: [Plan-Rec Module, Plans, Tactics, "[Message-Requirements]"]
      triggers: {pre: "Players need tactic advice", post: "Players follow the advice of the coach"}
      specification: "whenever coach-message-meets-requirements then GC-op is obliged to do inform(GC-op, Players, message)"
      norm: "IF coach-message-meets-requirements(Msg) THEN OBLIGED(GC-op, inform(GC-op, Players, Msg))"
    - id: apply-request
      description: "A-ref applies requests from H-TM, after H-ref decision"
      responsibilities: {initiation: [h-tm], action: [h-ref, a-ref]}
      resources: [requests, decisions]
      triggers: {pre: "H-TM requests a time-out or pick-up", post: "A-ref applies the request"}
      specification: "whenever request-granted(h-ref, h-tm, request) then A-ref is obliged to do apply-request(h-tm, request)"
      norm: "IF request-granted(h-ref, h-tm, Request) THEN OBLIGED(a-ref, apply-request(h-tm, Request))"
    - id: goalkeeper-privilege
      description: "Privilege of goalkeeper"
      responsibilities: {initiation: [goalkeeper], action: [goalkeeper]}
      resources: []
      triggers: {pre: "goalkeeper walks towards ownPenaltyArea", post: "goalkeeper is in ownPenaltyArea"}
      specification: "always goalkeeper is permitted to do in(goalkeeper, ownPenaltyArea)"
      norm: "PERMITTED(goalkeeper, in(goalkeeper, ownPenaltyArea))"

norm_library:
  source: "Appendix D"
  predicates:
    - {predicate: "in(<id>, <area, pos>)", parameters: "<id>: r in Robots; <area, pos>: domain areas or precise field positions (e.g. 'center', 'legalPos(Player)')"}
    - {predicate: "touch(<toucher>, (<bodypart>), <touchee>, (<t>))", parameters: "<toucher>, <touchee> in Agents"}
    - {predicate: "lift/hold(<id>, <object>, (<t>))", parameters: "object is most likely the ball; lifting means it is obviously off the ground"}
    - {predicate: "move(<id>, <manner, bodypart>)", parameters: "moving in a certain way, or moving certain body parts (e.g. arms)"}
    - {predicate: "communicate(<sender>, <receiver>, (direct), ({wireless, acoustic, visual}))", parameters: "between robots, or between h-tms and robots; 'direct' because coach-player communication is not allowed directly"}
    - {predicate: "is-stuck(<robot, ball>, <in(1), between(2)>, (<t>))", parameters: "e.g. a robot stuck in the goal net, or the ball stuck between two robots"}
    - {predicate: "is-lost(<id>, (<t>))", parameters: "e.g. a robot doing nothing or repeating itself"}
    - {predicate: "check((<checker>), <checkee>, <thing-to-check>)", parameters: "e.g. whether or not a robot violates a rule"}
    - {predicate: "look-at(<id>, <object, robot>, (<t>))", parameters: "mostly: a robot looking at the ball"}
    - {predicate: "chase/search(<id>, <object, robot>, (<t>))", parameters: "mostly: a robot chasing or searching the ball"}
    - {predicate: "stationary/kicking/falling/getting-up(<id>)", parameters: "mostly robots, in the process of that action"}
    - {predicate: "walk/leave(<id>, <area, pos>, (<t>))", parameters: "walking toward or leaving an area or position"}
    - {predicate: "damage(<id>, <object, area>)", parameters: "e.g. a robot damages the field"}
    - {predicate: "meet-requirements(<object>, [requirements])", parameters: "e.g. a message and the list of message requirements"}
    - {predicate: "gameSituation(<GameSituation>, (<Team>))", parameters: "e.g. KickOff, KickOff-Team"}
    - {predicate: "place(A-Ref, <object, robot>, <pos, area>)", parameters: "an a-ref may place robots or the ball; place(a-ref, robot, NOT field) removes the robot from the field"}
    - {predicate: "is-near(<id>, <area, pos, object, id>)", parameters: "e.g. a robot near the ball or a goal"}
  game_situations:
    - id: GoalSaved
      norm: "IF lifted(goalkeeper, ball, > $goalSavedLift) AND in(goalkeeper, ownPenaltyArea) THEN OBLIGED(h-ref, inform(h-ref, society, 'goalSaved'))"
    - id: GoalScored
      norm: "forall a in Attackers: IF DONE(a, in(ball, oppGoalArea) AND NOT touches(a, {hand, arm}, ball)) AND NOT gameSituation(KickOff) THEN OBLIGED(h-ref, counts(goal, GameSituation) AND inform(h-ref, society, 'goalScored'))"
      note: "The inside of the object 'goal' is ownGoalArea; the occurrence of scoring is called goal."
    - id: GoalScoredNotCounted
      name: "GoalScored, not counted"
      norm: "forall a in Attackers: IF DONE(a, in(ball, oppGoalArea)) AND (DONE(a, touches(a, {hand, arm}, ball)) OR gameSituation(KickOff)) THEN OBLIGED(h-ref, NOT counts(goal, GameSituation) AND inform(h-ref, society, 'notGoalScored'))"
      note: "A goal does not count when the ball was touched with hand or arm, or in the kick-off scene."
    - id: GameStuck
      norm: "forall p in Players: IF NOT DONE(p, game-changed('playing', > $gameStuck)) THEN OBLIGED(h-ref, [decide-penalty(h-ref, nearest-to-ball(Players), Inactive, standardRemovalPenalty)] OR [decide-stoppage(globalGameStuck, begin) AND gameSituation(KickOff, team(half-with-ball))])"
      note: "team(half-with-ball): the team defending the half the ball is on at the decision kicks off."
  violations:
    - id: Locomotion
      sanction: HrefDecision
      norm: "forall p in Players: IF DONE(p, moves(p, NOT bipedal) OR moves(p, NOT humanlike)) THEN OBLIGED(h-ref, decide-penalty(p, Locomotion, HrefDecision))"
      note: "No default penalty: 'HrefDecision' is a decision instance, different for each violation event (3.2.3)."
    - id: BallHolding
      sanction: standardRemovalPenalty
      norm: "exists g in Goalkeepers: IF DONE(g, holds(g, ball, > $ballHoldingMax) AND NOT in(g, ownPenaltyArea)) THEN OBLIGED(h-ref, decide-penalty(g, BallHolding, standardRemovalPenalty))"
    - id: Jamming
      sanction: "disqualification OR HrefDecision"
      norm: "forall b in Robots: IF DONE(b, [communicates(b, Robots, wireless) AND (uses(b, NOT correctProtocol) OR exceeds(b, max-nr-msg))] OR [communicates(b, Robots, acoustic) AND is-similar(ownCommunication, oppCommunication)] OR [communicates(b, Robots, visual) AND LEDcolor(b, 'orange')]) THEN OBLIGED(h-ref, decide-penalty(b, Jamming, disqualification OR HrefDecision))"
    - id: IllegalDefender
      sanction: standardRemovalPenalty
      norm: "exists g in Goalkeepers: forall x in {Defenders, Attackers}: IF DONE(g, in(g, ownPenaltyArea)) AND DONE(x, in(x, ownPenaltyArea)) THEN OBLIGED(h-ref, decide-penalty(x, IllegalDefender, standardRemovalPenalty))"
    - id: Pushing
      sanction: standardRemovalPenalty
      norm: "exists g in Goalkeepers: forall p in Players: forall o in Opponents: IF DONE(p, forceful-contact(p, o)) AND NOT (stationary(p) OR kicking(p) OR getting-up(p) OR chases(p, ball) OR is-stuck(ball, between(p, o))) AND NOT (p = g AND looking-at(p, ball) AND in(p, ownPenaltyArea)) THEN OBLIGED(h-ref, decide-penalty(p, Pushing, standardRemovalPenalty))"
      count_rule: {act: decide-penalty, free: $pushingFreeCount, every: 2, up_to: 12, per: half, escalated: disqualification,
                   text: "countPerGameHalf <= 4 OR 4 + 2 * count",
                   note: "Appendix D's count: the team's 4th, 6th, ... push in a half escalates, as the 2014 GameController ejected the robot whose push was the team's 4th, 6th, 8th, 10th or 12th; the monitor judges the h-ref's decision against it"}
    - id: ArmPlay
      sanction: standardRemovalPenalty
      norm: "forall p in Players: IF DONE(p, touches(p, {arm, hand}, ball)) OR (p = goalkeeper AND NOT in(p, ownPenaltyArea) AND DONE(p, touches(p, {arm, hand}, ball))) THEN OBLIGED(h-ref, decide-penalty(p, ArmPlay, standardRemovalPenalty))"
    - id: LeavingField
      sanction: standardRemovalPenalty
      norm: "forall p in Players: IF DONE(p, leaves(p, carpet) OR leaves(p, field) OR is-lost(p) OR is-stuck(p, in(goalnet), > $stuckInGoalnet)) THEN OBLIGED(h-ref, decide-penalty(p, LeavingField, standardRemovalPenalty))"
    - id: DamagingField
      sanction: standardRemovalPenalty
      norm: "forall p in Players: IF DONE(p, damages(p, field)) THEN OBLIGED(h-ref, decide-penalty(p, DamagingField, standardRemovalPenalty))"
    - id: CoachMotion
      sanction: disqualification
      norm: "exists c in Coaches: forall l in Bodyparts: IF DONE(c, moves(c, l) AND l != head AND l != arm) OR DONE(c, leaves(c, seatingPos)) THEN OBLIGED(h-ref, decide-penalty(c, CoachMotion, disqualification))"
    - id: Inactive
      form: 1
      sanction: standardRemovalPenalty
      norm: "forall p in Players: IF DONE(p, falling(p) AND NOT getting-up(p, < $fallenGetUp)) OR DONE(p, NOT walks(p, anyArea, > $inactiveAfter)) OR DONE(p, NOT searches(p, ball, > $inactiveAfter)) THEN OBLIGED(h-ref, decide-penalty(p, Inactive, standardRemovalPenalty))"
    - id: Inactive
      form: 2
      sanction: definiteRemoval
      norm: "forall p in Players: IF DONE(p, falling(p) AND NOT getting-up(p, > $fallenDefiniteRemoval)) THEN OBLIGED(h-ref, decide-penalty(p, Inactive, definiteRemoval))"

# The event vocabulary: the acts a person or machine records, named by the thesis's predicates. `args` are the
# event's arguments with their types (a trailing ? marks an optional one); `pattern` is the order in which the
# predicate's arguments stand after its actor in the tables, so the monitor can read landmarks and norms as
# patterns over events. `right` is the right of Appendix B the act needs (a role's norms may oblige more).
acts:
  source: "The predicates of Appendix B, C and D"
  list:
    check: {args: {robot: robot, violation: "violation?"}, pattern: [robot, violation], words: "check {robot} for {violation}", source: "Table C.1 penalty-decision λ1: check(h-ref, b, follow-rules(b, n))"}
    decide-penalty: {args: {robot: robot, violation: violation, penalty: "penalty?"}, pattern: [robot, violation, penalty], right: decide-penalty, words: "decide {penalty} for {robot} ({violation})", source: "Table B.7"}
    apply-penalty: {args: {robot: robot, penalty: penalty}, pattern: [robot, penalty], right: handle-robots, words: "apply {penalty} to {robot}", source: "Table B.6"}
    request: {args: {receiver: receiver, content: formula}, pattern: [receiver, content], words: "ask {receiver}: {content}", source: "Tables B.5, B.7: request(sender, receiver, content)"}
    decide-request: {args: {applicant: agent, request: formula, decision: decision}, pattern: [applicant, request, decision], right: decide-request, words: "decide {applicant}'s request {request}", source: "Table B.7"}
    apply-request: {args: {applicant: agent, request: formula}, pattern: [applicant, request], right: handle-robots, words: "carry out {applicant}'s request {request}", source: "Table B.6"}
    decide-stoppage: {args: {stoppage: stoppage, phase: phase}, pattern: [stoppage, phase], right: decide-stoppage, words: "decide the stoppage {stoppage} ({phase})", source: "Table B.7"}
    inform: {args: {receiver: receiver, content: formula}, pattern: [receiver, content], words: "tell {receiver}: {content}", source: "3.2.2 communicative acts: inform(sender, receiver, content)"}
    adjust-clock: {args: {state: clock-state, robot: "robot?", violation: "violation?", penalty: "penalty?", remaining: "seconds?"}, pattern: [state, at, robot], right: adjust-clock, words: "set the clock: {state} {robot}", source: "Table B.8; Table C.8 adjust-clock(timed-penalty-started, 0sec), with the penalty the GameController shows"}
    check-coach-message: {args: {message: text, verdict: bool}, pattern: [message, requirements], conditions: {Msg-Requirements: verdict}, right: check-coach-message, words: "check the coach message {message}", source: "Tables B.8, C.5"}
    send-message: {args: {receiver: receiver, message: text}, pattern: [receiver, message], right: message-via-GC-op, words: "send {receiver} the message {message}", source: "Table C.4"}
    drop: {args: {message: text, reason: "text?"}, pattern: [message], right: check-coach-message, words: "drop the coach message {message}", source: "Table C.5"}
    display: {args: {message: text, reason: "text?"}, pattern: [message], right: check-coach-message, words: "show the coach message {message}", source: "Table C.5; reason: why a message that failed a check is shown anyway (an override)"}
    communicate: {args: {receiver: receiver, channel: channel}, pattern: [receiver, channel], words: "communicate with {receiver} ({channel})", source: "Appendix D: communicate(sender, receiver, (direct), ({wireless, acoustic, visual}))"}
    decide-tactic: {args: {tactic: text, library: "text?"}, pattern: [library, tactic], right: decide-tactic, words: "decide the tactic {tactic}", source: "Table B.1"}
    place: {args: {object: text, pos: text}, pattern: [object, pos], right: handle-robots, words: "place {object} at {pos}", source: "Appendix D: place(A-Ref, <object, robot>, <pos, area>)"}
    repair: {args: {robot: robot}, pattern: [robot], words: "repair {robot}", source: "Table B.5, Table C.1"}
    forfeit: {args: {}, pattern: [], right: forfeit, words: "forfeit the match", source: "Table B.5"}
    finish-timeout: {args: {}, pattern: [], words: "end the timeout", source: "Table B.5: finish(TimeOut)"}
    ready-to-play: {args: {robot: "robot?"}, pattern: [robot], words: "say {robot} is ready to play", source: "Table B.5: ready-to-play(r)"}
    fall: {args: {}, pattern: [], words: "fall", source: "Appendix D: falling(p)"}
    get-up: {args: {}, pattern: [], words: "get up", source: "Appendix D: getting-up(p)"}
    hold-ball: {args: {}, pattern: [], words: "hold the ball", source: "Appendix D: holds(g, ball)"}
    release-ball: {args: {}, pattern: [], words: "release the ball", source: "Appendix D: holds(g, ball) ends"}
    walk: {args: {to: "text?"}, pattern: [to], words: "walk to {to}", source: "Appendix D: walk(id, area, (t))"}
    gain-ballPossession: {args: {object: "text?"}, pattern: [object], words: "gain the ball", source: "Tables B.3, C.6: gain-ballPossession(a1, ball)"}
    block-player: {args: {opponent: "robot?"}, pattern: [opponent], words: "block {opponent}", source: "Tables B.3, C.6: block-player(a2, Opponent)"}
    leave: {args: {area: "text?"}, pattern: [area], words: "leave {area}", source: "Appendix D: leave(id, area)"}
    switch-role: {args: {agent: agent, from: role, to: role, decided_by: text}, pattern: [], words: "switch {agent} from {from} to {to}", source: "3.2.3 role evolution"}
    swap-roles: {args: {agents: agents, roles: roles, decided_by: text}, pattern: [], words: "swap the roles of {agents}", source: "3.2.3 role evolution"}
    withdraw: {args: {reason: text}, pattern: [reason], words: "take the act back: {reason}", source: "Touchline: a correction (corrects_seq) that takes an act back, by the corrections' rights; the monitor folds the record without the act it corrects"}
  # The values the typed arguments may take.
  types:
    violation: {set: Violations}
    penalty: {set: Penalty, also: [HrefDecision, definiteRemoval]}
    decision: {values: [accept, reject]}
    stoppage: {set: Stoppage}
    phase: {values: [begin, end]}
    clock-state: {set: ClockState}
    channel: {values: [direct, wireless, acoustic, visual]}
    receiver: {also: [society, Players, Robots]}

# What the monitor watches beyond the role and scene norms: norms with the time bounds and triggers that make
# them checkable at match time, each with its source.
monitor:
  norms:
    - id: N1
      norm: "IF DONE(h-ref, decide-penalty(B, V, P)) THEN OBLIGED(a-ref, apply-penalty(B, P) BEFORE $applyDeadline)"
      source: "Tables 3.8 and B.6: the a-ref applies the h-ref's penalty decision; bound $applyDeadline (Touchline)"
    - id: srp-warning
      norm: "IF DONE(a-ref, apply-penalty(B, standardRemovalPenalty)) THEN OBLIGED(GC-op, adjust-clock(timed-penalty-10sec-left, $srpWarningAt, B) BEFORE $srpWarningAt)"
      source: "Table C.8: the GC-op announces 10 s left at 35 s"
    - id: srp-end
      norm: "IF DONE(a-ref, apply-penalty(B, standardRemovalPenalty)) THEN OBLIGED(GC-op, adjust-clock(timed-penalty-ended, $srpDuration, B) BEFORE $srpDuration)"
      source: "Table C.8: the removal ends at 45 s"
    - id: kickoff-set
      norm: "IF DONE(GC-op, inform(GC-op, Robots, 'ready')) THEN OBLIGED(GC-op, inform(GC-op, Robots, 'set') BEFORE $kickoffReadyMax)"
      source: "Table C.7: the players walk to legal positions in at most 45 s"
    - id: timeout-end
      norm: "IF DONE(h-ref, decide-request(h-tm, timeout, 'accept')) THEN OBLIGED(h-tm, finish-timeout BEFORE $timeoutMax)"
      source: "Table B.5: finish(TimeOut, < 5min)"
    - id: ready-after-timeout
      norm: "IF DONE(h-tm, finish-timeout) THEN OBLIGED(h-tm, ready-to-play BEFORE $readyToPlayMax)"
      source: "Table B.5: ready-to-play(r, <= 2min) after the timeout"
    - id: drop-failing-message
      norm: "IF DONE(GC-op, check-coach-message(Msg, [Msg-Requirements])) AND [Msg-Requirements] = false THEN OBLIGED(GC-op, drop(GC-op, Msg) BEFORE DONE(GC-op, inform(GC-op, Players, Msg)))"
      source: "Tables B.8 and C.5: a message that fails the requirements is dropped, not forwarded; forwarding it violates this"
    - id: check-each-message
      norm: "IF DONE(coach, send-message(coach, GC-op, Msg)) THEN OBLIGED(GC-op, check-coach-message(Msg, [Msg-Requirements]))"
      source: "Tables B.8 and C.5: OBLIGED(GC-op, check-coach-message(Msg, [Msg-Requirements])), for each message"
  # Robot conditions kept as timers: a robot that does not get up, or holds the ball, for too long.
  timers:
    - {id: fallen, start: fall, stop: get-up, after: $fallenGetUp, violation: Inactive, penalty: standardRemovalPenalty, source: "Appendix D, Inactive 1"}
    - {id: fallen-long, start: fall, stop: get-up, after: $fallenDefiniteRemoval, violation: Inactive, penalty: definiteRemoval, source: "Appendix D, Inactive 2"}
    - {id: ball-holding, start: hold-ball, stop: release-ball, after: $ballHoldingMax, violation: BallHolding, penalty: standardRemovalPenalty, source: "Table B.2; Appendix D, BallHolding"}

# The game's state as the monitor keeps it (the GameController's view of the match): which acts change the
# robots' states, the half and its clock, the score and the penalties' timers. Rule sets that extend this one
# inherit it; a rule set of another year writes its own. The monitor reads only this, never a hard-coded rule.
game:
  source: "Tables B.8, C.7 and C.8; Appendix B, RobotState"
  states:
    act: inform
    receivers: [Robots, Players]
    values: [initial, ready, set, playing, finished]
    initial: initial
    running: [playing]
    running_once_played: [ready, set]
    next_half: {from: finished, to: ready}
    competition_phase: {predicate: competitionPhase, long: playOff, source: "the 2015 GameController: gameType play-off (RoboCupGameControlData.h version 9) stops the clock in ready and set"}
    source: >-
      Table B.8 and C.7: inform(GC-op, Robots, RobotState); the half's clock runs while the robots play, and (the
      2014 and 2015 GameControllers) in ready and set once the half has begun, except in a play-off
  half:
    next: {act: adjust-clock, args: {state: half-game}}
    duration: $halfDuration
    source: "Table B.8: adjust-clock(half-game); SPL rulebook: halves of 10 minutes"
  goal:
    act: inform
    situation: GoalScored
    source: "Table B.8: inform(GC-op, society, gameSituation(GoalScored, team))"
  decisions:
    act: decide-penalty
    source: "Table B.7: decide-penalty(h-ref, b, violation, penalty)"
  penalties:
    start:
      - {act: apply-penalty, source: "Table B.6: the a-ref removes the robot"}
      - {act: adjust-clock, args: {state: timed-penalty-started}, source: "Table C.8 λ2: the GC-op starts the penalty's clock"}
    warn: {act: adjust-clock, args: {state: timed-penalty-10sec-left}, source: "Table C.8 λ3"}
    end: {act: adjust-clock, args: {state: timed-penalty-ended}, source: "Table C.8 λ4"}
    timed:
      standardRemovalPenalty: {duration: $srpDuration, warning: $srpWarningAt, source: "Table C.8: 45 s off the field, 10 s left announced at 35 s"}
    source: "Table C.8, the standard removal penalty; a penalty without a duration lasts until its end is announced"
  requests:
    ask: request
    decide: decide-request
    apply: apply-request
    source: "Tables B.5 to B.7: request, decide-request, apply-request"
  stuck:
    after: $gameStuck
    by: robot
    source: "Appendix D, GameStuck: NOT game-changed('playing', > 15sec)"

# The coach's tactic library (thesis 6.1.1: tactics are part of the implementation, not of the society): a
# message per situation, each within the message requirements by construction (tests check it).
tactics:
  source: "Touchline's tactic library, after thesis 6.1.1 (team tactics decided from the recognised behaviours)"
  list:
    - {id: push-up, when: GoToOwnGoal, message: "push up together", meaning: "most field players head for our own goal: move the team forward"}
    - {id: hold-shape, when: GoToOppGoal, message: "keep the shape", meaning: "most field players attack: keep the defence in place"}
    - {id: spread-out, when: undecided, message: "spread out wide", meaning: "no clear movement: make room"}

# The GameController on the field network (RoboCupGameControlData.h of the 2015 GameController, version 9,
# and of GameController 3, version 18). The operator enters every change into the GameController, so each
# change of a field becomes the acts listed here, recorded by the agent that enacts the `actor` role. Values
# of `{...}` are filled in from the packet: {value} the field's named value, {team} the side (home or away),
# {robot} the robot's agent key, {violation} {penalty} {remaining} from the penalty tables below, {message}
# a coach message. An argument whose value is unknown (a penalty without a thesis violation) is left out.
# Who may correct a recorded act (an event naming another in corrects_seq); both stay in the log, the monitor
# folds the correction in place of the act it corrects.
corrections:
  source: "Touchline: the record's rule; Table B.7 (the h-ref decides the game), Table B.8 (the GC-op keeps the GameController)"
  undo_window: 30
  by_role:
    h-ref: [h-ref, a-ref]
    GC-op: [GC-op]
  gamecontroller: [GC-op]
  note: >-
    An author corrects its own act within 30 s of match time; the head referee corrects the referees' acts and the
    GC-op the GameController's at any time; admins correct anything. Any other correction is refused (403).

gamecontroller:
  source: "RoboCupGameControlData.h of the 2015 GameController and of GameController 3 (shared/design/gamecontroller.md)"
  actor: GC-op
  match_time: >-
    Match time is the time the GameController's clock has run: a period (the first and second half,
    $halfDuration each; the two halves of overtime, $overtimeHalfDuration each; the penalty shoot-out, right after
    the last half played) starts where the one before it ended, at its nominal start at the earliest, and within
    it each fall of secsRemaining adds to the match time. A rise (a timeout's rewind, extra time, a restarted
    GameController) adds nothing and freezes nothing; a clock that overflows below 0 goes on past the half's length
    until the half is finished. The clock stands while the GameController's does; t never goes back.
  changes:
    - id: state
      packet: "state (both versions)"
      values: {0: initial, 1: ready, 2: set, 3: playing, 4: finished, 5: standby}
      acts:
        - {act: inform, args: {receiver: Robots, content: "'{value}'"}}
      source: "Table C.7: DONE(GC-op, inform(GC-op, p, 'playing')); Appendix B, RobotState"
    - id: half
      packet: "firstHalf (both versions) turns from 1 to 0"
      acts:
        - {act: adjust-clock, args: {state: half-game}}
      source: "Table B.8: OBLIGED(GC-op, adjust-clock(ClockState)), ClockState half-game"
    - id: game_phase
      packet: "secondaryState (version 9), gamePhase (version 18)"
      values: {0: normal, 1: penaltyShootout, 2: overtime, 3: timeout}
      acts:
        - {act: inform, args: {receiver: society, content: "gamePhase({value})"}}
      source: "Appendix B, GameSituation ShootOut and Stoppage; the GameController's game phases"
    - id: competition_phase
      packet: "gameType (version 9), competitionPhase (versions 15 to 18): recorded when it is a play-off or changes"
      values: {0: roundRobin, 1: playOff, 2: dropIn}
      acts:
        - {act: inform, args: {receiver: society, content: "competitionPhase({value})"}}
      source: "RoboCupGameControlData.h: GAME_PLAYOFF / COMPETITION_PHASE_PLAYOFF, a long game (GameController 3's timer.rs)"
    - id: clock_rise
      packet: "secsRemaining rises within a half (a timeout's rewind of the clock, extra time); the shoot-out's shots are not"
      acts:
        - {act: inform, args: {receiver: society, content: "clockRaised({value})"}}
      source: "GameController 3, actions/timeout.rs (the primary timer rewound to where the stoppage began) and add_extra_time.rs"
    - id: set_play_ended
      packet: "setPlay returns to 0 (GameController 3: the set play's time ran out, or the ball moved)"
      acts:
        - {act: inform, args: {receiver: Robots, content: "setPlay(none)"}}
      source: "GameController 3, actions/finish_set_play.rs: the set play ends"
    - id: stopped
      packet: "stopped (the HSL's control data, versions 19 and 20): play stopped, or resumed"
      values: {0: resumed, 1: stopped}
      acts:
        - {act: inform, args: {receiver: Robots, content: "play({value})"}}
      source: "HSL GameController, actions/stop_play.rs and start_set_play.rs (a free kick stops play): every clock stands while play is stopped (timer.rs)"
    - id: caution
      packet: "RobotInfo.cautions rises (versions 19 and 20), or falls as the robot is sent off (the second caution)"
      acts:
        - {act: inform, args: {receiver: "{robot}", content: "'caution'"}}
      source: "HSL GameController, actions/penalize.rs: a caution (yellow card) counts; the second is a sending-off"
    - id: warning
      packet: "RobotInfo.warnings rises (version 19)"
      acts:
        - {act: inform, args: {receiver: "{robot}", content: "'warning'"}}
      source: "HSL GameController 6, RoboCupGameControlData.h version 19: RobotInfo.warnings"
    - id: illegal_communication
      packet: "TeamInfo.score falls to 0 with messageBudget at 0, or by more than one at once (versions 15 to 18)"
      acts:
        - {act: inform, args: {receiver: society, content: "gameSituation(IllegalCommunication, {team})"}}
      source: "GameController 3, actions/team_message.rs: a team over its message budget, or sending an illegal message, gets score 0"
    - id: set_play
      packet: "setPlay with kickingTeam (version 18); its end is set_play_ended"
      values: {0: ~, 1: goalKick, 2: pushingFreeKick, 3: cornerKick, 4: kickIn, 5: penaltyKick}
      acts:
        - {act: inform, args: {receiver: Robots, content: "setPlay({value}, {team})"}}
      source: "GameController 3's set plays (the thesis's rules of 2014 had none)"
    - id: kick_off
      packet: "kickOffTeam (version 9); kickingTeam outside set plays (version 18); 255 names no team"
      acts:
        - {act: inform, args: {receiver: society, content: "gameSituation(KickOff, {team})"}}
      source: "Appendix B, GameSituation KickOff; Table C.7 alias gameSituation(KickOff, KickOffTeam)"
    - id: goal
      packet: "TeamInfo.score rises by one"
      acts:
        - {act: inform, args: {receiver: society, content: "gameSituation(GoalScored, {team})"}}
      source: "Appendix D, GoalScored: counts(goal, GameSituation)"
    - id: goal_undone
      packet: "TeamInfo.score falls by one (the operator's undo): a correction of the side's newest goal"
      corrects: goal
      acts:
        - {act: inform, args: {receiver: society, content: "'notGoalScored'"}}
      source: "Appendix D, GoalScored not counted: inform(h-ref, society, 'notGoalScored')"
    - id: penalty_started
      packet: "RobotInfo.penalty turns from 0 to a penalty code"
      acts:
        - {act: inform, args: {receiver: "{robot}", content: "'penalized'"}}
        - {act: adjust-clock, args: {state: timed-penalty-started, robot: "{robot}", violation: "{violation}", penalty: "{penalty}", remaining: "{remaining}"}}
      source: "Table C.8 λ2: inform(GC-op, p, 'penalized') AND adjust-clock(timed-penalty-started, 0sec)"
    - id: penalty_clock
      packet: "RobotInfo.secsTillUnpenalised rises from 0 with the same penalty (the HSL's, 19 and 20: a penalty's timer starts once the robot is off the field)"
      acts:
        - {act: adjust-clock, args: {state: timed-penalty-started, robot: "{robot}", violation: "{violation}", penalty: "{penalty}", remaining: "{remaining}"}}
      source: "HSL GameController, actions/unpenalize.rs: the first unpenalize of a penalized robot starts its timer (penalize.rs gives it none); Table C.8 λ2: adjust-clock(timed-penalty-started)"
    - id: penalty_warning
      packet: "RobotInfo.secsTillUnpenalised falls to 10 or less, from more"
      below: 10
      acts:
        - {act: adjust-clock, args: {state: timed-penalty-10sec-left, robot: "{robot}"}}
      source: "Table C.8 λ3: adjust-clock(timed-penalty-10sec-left, $srpWarningAt)"
    - id: penalty_ended
      packet: "RobotInfo.penalty returns to 0"
      acts:
        - {act: adjust-clock, args: {state: timed-penalty-ended, robot: "{robot}"}}
      source: "Table C.8 λ4: adjust-clock(timed-penalty-ended, $srpDuration)"
    - id: coach_message
      packet: "TeamInfo.coachSequence changes (version 9) for a message the GC-op's queue did not forward"
      acts:
        - {act: inform, args: {receiver: Players, content: "'{message}'"}}
      source: "Table C.5: inform(GC-op, Players, Msg)"
  # Penalty codes per version: the GameController's name, the norm library's violation, the sanction.
  # `substitute` marks a robot that is not on the field; it is no penalty.
  penalties:
    9:
      1: {name: "illegal ball contact", violation: BallHolding, penalty: standardRemovalPenalty}
      2: {name: "player pushing", violation: Pushing, penalty: standardRemovalPenalty}
      3: {name: "illegal motion in set", penalty: standardRemovalPenalty}
      4: {name: "inactive player", violation: Inactive, penalty: standardRemovalPenalty}
      5: {name: "illegal defender", violation: IllegalDefender, penalty: standardRemovalPenalty}
      6: {name: "leaving the field", violation: LeavingField, penalty: standardRemovalPenalty}
      7: {name: "kick-off goal", penalty: standardRemovalPenalty}
      8: {name: "request for pick-up", penalty: standardRemovalPenalty}
      9: {name: "coach motion", violation: CoachMotion, penalty: disqualification}
      14: {name: "substitute", substitute: true}
      15: {name: "manual", penalty: HrefDecision}
    # GameController 3: versions 15 to 18 share their codes but 11 (versions.py). Code 1 is ball holding *or*
    # playing with arms/hands: the packet cannot tell which violation it was.
    15: &gc3
      1: {name: "illegal ball contact (ball holding, or arms/hands)", penalty: standardRemovalPenalty}
      2: {name: "player pushing", violation: Pushing, penalty: standardRemovalPenalty}
      3: {name: "illegal motion in set", penalty: standardRemovalPenalty}
      4: {name: "inactive player", violation: Inactive, penalty: standardRemovalPenalty}
      5: {name: "illegal position", violation: IllegalDefender, penalty: standardRemovalPenalty}
      6: {name: "leaving the field", violation: LeavingField, penalty: standardRemovalPenalty}
      7: {name: "request for pick-up", penalty: standardRemovalPenalty}
      8: {name: "local game stuck", violation: Inactive, penalty: standardRemovalPenalty}
      9: {name: "illegal position in set", penalty: standardRemovalPenalty}
      10: {name: "player stance", penalty: standardRemovalPenalty}
      14: {name: "substitute", substitute: true}
      15: {name: "manual", penalty: HrefDecision}
    16:
      <<: *gc3
      11: {name: "illegal motion in initial", penalty: standardRemovalPenalty}
    17: &gc3-standby
      <<: *gc3
      11: {name: "illegal motion in standby", penalty: standardRemovalPenalty}
    18: *gc3-standby

# Where the spec departs from the letter of the thesis text, and why.
errata:
  - where: "Table C.1, result r1"
    thesis: "DONE(h-tm, h-ref, request(pickup(Robots)))"
    spec: "DONE(h-tm, request(h-tm, h-ref, pickup(Robots)))"
    why: "DONE takes an agent and a formula; the request's own form names sender and receiver (as in the pattern)."
  - where: "Table 3.8 and Table C.8"
    thesis: "SRP"
    spec: "standardRemovalPenalty"
    why: "SRP abbreviates the Penalty set's standardRemovalPenalty (Table 3.8 caption)."
  - where: "Table C.7, landmark λ3"
    thesis: "gameSituation('kickOff')"
    spec: "gameSituation(KickOff)"
    why: "The GameSituation set of Appendix B names it KickOff."
  - where: "Table C.8, landmark λ1"
    thesis: "decide-penalty(h-ref, p, SRP)"
    spec: "decide-penalty(h-ref, p, Violation, standardRemovalPenalty)"
    why: "decide-penalty names the violation too (Tables 3.8, B.7, C.1)."
  - where: "Table B.8, count-aloud(last-5sec, ...)"
    thesis: "count-aloud(last-5sec, {half-game, end-game})"
    spec: "count-aloud(last($countAloudLast), {half-game, end-game})"
    why: "The number becomes a rule-set parameter."
  - where: "Table C.7, landmarks λ1-λ3"
    line: 1680
    thesis: "inform(GC-op, p, 'ready') AND DONE(p, walk(p, legalPos(p, ownHalf, ≤ 45 sec)))"
    spec: "inform(GC-op, s, 'ready') AND DONE(s, walk(s, legalPos(s, ownHalf, <= $kickoffReadyMax)))"
    why: "The scene binds s (forall s in {Players, Opponents}); p is unbound: the slip fixed in Jamming and Pushing, fixed here too."
  - where: "Appendix D, GameStuck"
    line: 1778
    thesis: "decide-penalty(h-ref, Player(nearest-to-ball), SRP) ... gameSituation(kickOff, team(half-with-ball))"
    spec: "decide-penalty(h-ref, nearest-to-ball(Players), Inactive, standardRemovalPenalty) ... gameSituation(KickOff, team(half-with-ball))"
    why: "The two corrections made in C.7 (KickOff is the GameSituation's name) and C.8 (decide-penalty names the violation) made here too; a stuck robot is penalised as inactive, as the GameController's penalty 4 (inactive player: fallen, inactive, local game stuck) does."
  - where: "Table B.5, the h-tm's norms"
    line: 1395
    thesis: "THEN PERMITTED(h-tm, request(h-tm, h-ref, TimeOut), t)"
    spec: "THEN PERMITTED(h-tm, request(h-tm, h-ref, TimeOut))"
    why: "The norm language's PERMITTED takes a holder and a form; the t is the time of the stoppage, which the condition DONE(h-ref, decide-stoppage(Stoppage, begin)) already fixes."
  - where: "Appendix D, Jamming"
    line: 1794
    thesis: "D_r[...] and LEDcolor(r, 'orange')"
    spec: "DONE(b, ...) and LEDcolor(b, 'orange')"
    why: "The quantifier binds b; r is unbound."
  - where: "Appendix D, Pushing"
    line: 1802
    thesis: "forceful-contact(p, y) ... is-stuck(ball, between(p, y))"
    spec: "forceful-contact(p, o) ... is-stuck(ball, between(p, o))"
    why: "The quantifier binds o in Opponents; y is unbound."
  - where: "Figure 3.4 and Table C.6, help(FP) landmark λ3"
    thesis: "Figure 3.4: is-near OR block-player; Table C.6: is-near AND block-player"
    spec: "is-near AND block-player"
    why: "The table (semi-formal and formal) is followed."
  - where: "Table B.1 rights, Table 3.7 scene names"
    thesis: "decide-tactic(coach, (Team)Tactic); help(FP); communication(CoachMsg, Players)"
    spec: "decide-tactic(coach, Tactics); scene ids help-FP and communicate-coach-message (their thesis names kept as aliases)"
    why: "Identifiers in the norm language are plain names."

# Gaps the thesis itself admits or shows. `touchline verify` finds each one again and reports it as a warning
# with this source; a gap it finds that is not listed here is an error.
known_gaps:
  - rule: om3-objective-has-scene
    subjects: [goalkeeper.o1, attacker.o1, defender.o1, defender.o2]
    source: "3.5.1: defend-goal, score-goal, block-player and help-defend-goal depend entirely on agent design"
  - rule: om3-objective-has-scene
    subjects: [GC-op.o1, h-ref.o4]
    source: "3.5.1: manage-game-clock and keep-time are purely institutional"
  - rule: om3-objective-has-scene
    subjects: [coach.o2, goalkeeper.o2, attacker.o3, defender.o3, h-tm.o2]
    source: "3.2.3: follow-rules 'should always be happening'; no scene script is given for it"
  - rule: om3-objective-has-scene
    subjects: [h-ref.o1]
    source: "3.2.2: robot-acceptance is achieved through penalty-decisions and request-decisions, not directly"
  - rule: om3-objective-has-scene
    subjects: [GC-op.o2]
    source: "3.2.3: no scene script is given for communicating robot states (the KickOff special scene uses it, and special scenes are not related to role objectives)"
  - rule: scene-has-script
    subjects: [help-defend-goal, block-player, score-goal, defend-goal]
    source: "3.2.3: further specification of the player scenes depends on the implementation of agent plans"
  - rule: om1-scene-roles-exist
    subjects: ["block-player:Opponent", "score-goal:Opponent", "kick-off:Opponents"]
    source: "3.2.2: the opponent's agents are just 'Opponent', outside the society"
  - rule: om2-result-is-objective
    subjects: ["communicate-coach-message.r1:display"]
    source: "Table C.5 result r1 displays the message; GC-op's Πo3 (Table B.8) names only check, inform or drop"
  - rule: norm-holder-in-role
    subjects: ["a-ref.norms[3]"]
    source: "Table B.6 lists OBLIGED(h-ref, have-clothes({black, blue}, noPattern)) among the a-ref's norms"
  - rule: sanction-in-penalty-set
    subjects: ["Inactive.2:definiteRemoval"]
    source: "Appendix D, Inactive 2 names definiteRemoval, which the Penalty set of Appendix B lacks"
  - rule: dependency-typed-by-rsct
    subjects: ["GC-op->attacker", "GC-op->coach", "GC-op->defender", "GC-op->goalkeeper", "GC-op->h-ref", "a-ref->attacker", "a-ref->coach", "a-ref->defender", "a-ref->goalkeeper", "a-ref->h-ref", "attacker->h-ref", "coach->GC-op", "coach->h-ref", "defender->h-ref", "goalkeeper->h-ref", "h-tm->a-ref", "h-tm->attacker", "h-tm->coach", "h-tm->defender", "h-tm->goalkeeper"]
    source: "3.2.3: the RSCT definition types player-player dependencies (network), the h-ref's on others (hierarchy) and the h-tm's on the h-ref (market); Table 3.3's other dependencies get no type"
  - rule: rsct-prose-agrees
    subjects: ["market"]
    source: "3.2.3 prose: 'a market dependency between the Head-Referee and Assistant-Referee roles'; the RSCT definition gives market from h-tm to h-ref"
