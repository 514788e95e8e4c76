"""The `touchline` command: serve, db upgrade, demo."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from sqlmodel import Session

from webapp.settings import get_settings


def _serve(args) -> int:
    import uvicorn

    from webapp.app import create_app
    from webapp.db import upgrade

    settings = get_settings()
    host = args.host or settings.host
    port = args.port if args.port is not None else settings.port
    upgrade(settings.database_url)
    print(f"Touchline serving at http://{host}:{port}  (database: {settings.database_url})", flush=True)
    uvicorn.run(create_app(settings, migrate=False), host=host, port=port, log_level=args.log_level)
    return 0


def _db_upgrade(args) -> int:
    from webapp.db import upgrade

    settings = get_settings()
    upgrade(settings.database_url, args.revision)
    print(f"database at {args.revision}: {settings.database_url}")
    return 0


def _demo(args) -> int:
    from webapp.db import make_engine, upgrade
    from webapp.demo import load_demo

    settings = get_settings()
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    import os

    from webapp.demo import DEFAULT_DEMO_PASSWORD, DEMO_USERS, load_demo_users

    password = os.environ.get("TOUCHLINE_DEMO_PASSWORD", DEFAULT_DEMO_PASSWORD)
    with Session(engine) as session:
        match, created = load_demo(session)
        made = load_demo_users(session, match, password)
        print(f"demo match {match.id} {'created' if created else 'already present'}: {match.name}")
        if made:
            print(f"demo accounts {', '.join(made)} with the password {password!r} (set TOUCHLINE_DEMO_PASSWORD to choose another)")
        else:
            print(f"demo accounts: {', '.join(n for n, _ in DEMO_USERS)} (they exist already)")
    engine.dispose()
    return 0


def _verify(args) -> int:
    import json

    from webapp.society.spec import SpecError, load_path, load_society
    from webapp.society.verification import ERROR, summary, verify

    try:
        society = load_path(args.file) if args.file else load_society(args.rule_set)
    except SpecError as exc:
        if args.json:
            print(json.dumps({"rule_set": args.rule_set, "load_errors": exc.problems}, indent=2))
        else:
            print("\n".join(exc.problems), file=sys.stderr)
        return 2
    except KeyError:
        print(f"unknown rule set {args.rule_set!r}", file=sys.stderr)
        return 2
    findings = verify(society)
    counts = summary(findings)
    if args.json:
        print(json.dumps({"rule_set": society.rule_set, "summary": counts, "findings": [f.as_dict() for f in findings]}, indent=2))
    else:
        for f in findings:
            admitted = f" [admitted: {f.admitted_by}]" if f.admitted_by else ""
            print(f"{f.severity:7} {f.rule:28} {f.subject}: {f.message} ({f.source}){admitted}")
        print(f"{society.rule_set}: {counts['error']} errors, {counts['warning']} warnings, {counts['info']} notes")
    return 1 if counts[ERROR] else 0


def _session():
    from webapp.db import make_engine, upgrade

    settings = get_settings()
    upgrade(settings.database_url)
    return Session(make_engine(settings.database_url))


def _users_add(args) -> int:
    import getpass

    from webapp.auth import accounts
    from webapp.errors import InputError

    password = args.password
    if password is None:
        password = getpass.getpass(f"password for {args.name}: ")
        if password != getpass.getpass("again: "):
            print("the passwords differ", file=sys.stderr)
            return 2
    with _session() as session:
        try:
            user = accounts.add_user(session, args.name, password, admin=args.admin)
        except InputError as exc:
            print("; ".join(p["msg"] for p in exc.problems), file=sys.stderr)
            return 2
    print(f"user {user.name} added{' (admin)' if user.is_admin else ''}")
    return 0


def _users_link(args) -> int:
    from webapp import store
    from webapp.auth import accounts
    from webapp.errors import InputError, NotFound

    with _session() as session:
        try:
            store.get_match(session, args.match)
            if args.agent not in store.agent_keys(session, args.match):
                raise InputError.at(["agent"], f"match {args.match} has no agent {args.agent}")
            accounts.link_agent(session, args.name, args.match, args.agent)
        except (InputError, NotFound) as exc:
            print(getattr(exc, "problems", None) and exc.problems[0]["msg"] or str(exc), file=sys.stderr)
            return 2
    print(f"{args.name} acts as {args.agent} in match {args.match}")
    return 0


def _tokens_create(args) -> int:
    from sqlmodel import select

    from webapp import store
    from webapp.auth import accounts
    from webapp.errors import NotFound
    from webapp.models import User

    if (args.match is None) != (args.agent is None):
        print("give --match and --agent together", file=sys.stderr)
        return 2
    with _session() as session:
        user = session.exec(select(User).where(User.name == args.user)).first() if args.user else None
        if args.user and user is None:
            print(f"unknown user {args.user}", file=sys.stderr)
            return 2
        if args.match is not None:
            try:
                store.get_match(session, args.match)
            except NotFound:
                print(f"unknown match {args.match}", file=sys.stderr)
                return 2
            if args.agent not in store.agent_keys(session, args.match):
                print(f"match {args.match} has no agent {args.agent}", file=sys.stderr)
                return 2
        token = accounts.create_token(session, args.name, user=user, match_id=args.match, agent=args.agent)
    scope = f"acts as {args.agent} in match {args.match}" if args.agent else (f"acts as user {args.user}" if user else "reads only")
    print(f"token {args.name}: {scope}; shown once, stored hashed")
    print(token)
    return 0


def _tokens_revoke(args) -> int:
    from webapp.auth import accounts

    with _session() as session:
        n = accounts.revoke_token(session, args.name)
    print(f"revoked {n} token(s) named {args.name}")
    return 0 if n else 1


def _import_spl_status(args) -> int:
    from webapp import store
    from webapp.ingest import spl_status
    from webapp.models import MatchCreate, MatchStatus

    with _session() as session:
        for path in args.paths:
            if not path.exists():
                print(f"no such file: {path}", file=sys.stderr)
                return 2
            if args.match is not None:
                match = store.get_match(session, args.match)
            else:
                match = store.create_match(session, MatchCreate(
                    name=args.name or f"{path.stem} ({path.parent.name})", competition=args.competition,
                    home_team=args.home_name, away_team=args.away_name, status=MatchStatus.finished))

            def progress(done: int, total: int) -> None:
                print(f"  {path.name}: {done}/{total} poses ({100 * done // total} %)", flush=True)

            n = spl_status.import_file(session, path, match, args.home_team, progress)
            print(f"imported {n} poses from {path} into match {match.id} ({match.name})")
    return 0


def _read_windows(paths: list[Path], home_team: int, label, prefix: bool = True, progress=sys.stderr) -> list:
    """Labelled windows (label: tracks -> windows) of SPL status recordings, reading them with progress; with
    prefix, each agent is named after its recording so robots of different files stay apart."""
    from webapp.ingest import spl_status
    from webapp.recognition.labels import tracks_from_poses

    out = []
    for i, path in enumerate(paths):
        print(f"reading {path} ({i + 1}/{len(paths)})", file=progress, flush=True)
        found = label(tracks_from_poses(spl_status.poses(spl_status.read(path), home_team)))
        out += [w.__class__(f"{path.stem}:{w.agent}", w.track, w.label, w.start) for w in found] if prefix else found
    return out


def _recognition_evaluate(args) -> int:
    import json

    from webapp.recognition import evaluate as ev
    from webapp.recognition.labels import windows
    from webapp.society.spec import load_society

    if args.task == "anticipate":
        print(f"task {args.task}: not built yet (recognise and role are)", file=sys.stderr)
        return 2
    params = load_society(args.rule_set).parameters
    goal_x, length, width = params["fieldLength"].value / 2, params["fieldLength"].value, params["fieldWidth"].value
    if args.task == "role":
        return _role_evaluate(args, goal_x, length, width)

    def load(paths):
        return _read_windows(paths, args.home_team, lambda tracks: windows(tracks, goal_x))

    train = load(args.train)
    runs = []
    if args.test:
        runs.append(("train/test", ev.evaluate_recognise(train, load(args.test), goal_x, length, width, margin=args.margin)))
    else:
        runs.append(("80/20 by robot", ev.evaluate_recognise(*ev.robot_split(train), goal_x, length, width, margin=args.margin)))
        for i, (tr, te) in enumerate(ev.robot_folds(train, args.folds)):
            runs.append((f"fold {i + 1}/{args.folds}", ev.evaluate_recognise(tr, te, goal_x, length, width, margin=args.margin)))
    report = {"task": args.task, "windows": len(train), "thesis": {"GoToOppGoal": 0.916, "GoToOwnGoal": 0.444}, "runs": dict(runs)}
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        for name, r in runs:
            for model in ("markov_chain", "naive_floor", "gaussian_hmm", "logistic_regression"):
                if model not in r:
                    continue
                m = r[model]
                precision = ", ".join(f"{c} {v['precision']:.3f}" for c, v in m["classes"].items())
                print(f"{name:16} {model:13} precision {precision}; macro-F1 {m['macro_f1']:.3f}; undecided {m['undecided']:.1%}")
    return 0


def _role_evaluate(args, goal_x: float, length: float, width: float) -> int:
    import json

    from webapp.recognition import evaluate as ev
    from webapp.recognition.labels import role_windows

    found = _read_windows(args.train + (args.test or []), args.home_team, role_windows)
    report = {"task": "role", "split": "leave one robot out", **ev.evaluate_role(found, goal_x, length, width)}
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"{report['windows']} windows of {len(report['robots'])} robots, leaving one robot out at a time")
        for model in ("markov_chain", "goal_distance", "naive_floor"):
            m = report[model]
            per = "; ".join(f"{c} precision {v['precision']:.3f} recall {v['recall']:.3f}" for c, v in m["classes"].items())
            print(f"{model:14} {per}; macro-F1 {m['macro_f1']:.3f}; undecided {m['undecided']:.1%}")
    return 0


def _recognition_train(args) -> int:
    from webapp.recognition import online
    from webapp.recognition.labels import windows
    from webapp.society.spec import load_society

    params = load_society(args.rule_set).parameters
    goal_x, length, width = params["fieldLength"].value / 2, params["fieldLength"].value, params["fieldWidth"].value
    found = _read_windows(args.train, args.home_team, lambda tracks: windows(tracks, goal_x), prefix=False, progress=sys.stdout)
    model = online.train(found, goal_x, length, width, margin=args.margin)
    with _session() as session:
        row = online.store_model(session, args.name, model, found, [str(p) for p in args.train])
    print(f"model {row.id} ({row.name}) trained on {len(found)} windows: {row.training['labels']}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="touchline", description="Touchline: RoboCup SPL matches as an OperA organisation.")
    sub = parser.add_subparsers(dest="command", required=True)

    serve = sub.add_parser("serve", help="migrate the database and serve the web app")
    serve.add_argument("--host", default=None, help="bind address (default TOUCHLINE_HOST or 127.0.0.1)")
    serve.add_argument("--port", type=int, default=None, help="port (default TOUCHLINE_PORT or 8000)")
    serve.add_argument("--log-level", default="info")
    serve.set_defaults(func=_serve)

    db = sub.add_parser("db", help="database maintenance")
    db_sub = db.add_subparsers(dest="db_command", required=True)
    up = db_sub.add_parser("upgrade", help="bring the database to a migration revision (default: head)")
    up.add_argument("revision", nargs="?", default="head")
    up.set_defaults(func=_db_upgrade)

    demo = sub.add_parser("demo", help="load the demo match (once; running it again changes nothing)")
    demo.set_defaults(func=_demo)

    verify = sub.add_parser("verify", help="verify the society spec of a rule set (exits 1 on errors)")
    verify.add_argument("--rule-set", default="thesis")
    verify.add_argument("--file", type=Path, default=None, help="a spec file to check instead of a rule set")
    verify.add_argument("--json", action="store_true")
    verify.set_defaults(func=_verify)

    users = sub.add_parser("users", help="accounts of the people who use Touchline")
    users_sub = users.add_subparsers(dest="users_command", required=True)
    add = users_sub.add_parser("add", help="add a user (the password is asked for when not given)")
    add.add_argument("name")
    add.add_argument("--admin", action="store_true", help="may create matches and assign contracts")
    add.add_argument("--password", default=None)
    add.set_defaults(func=_users_add)
    link = users_sub.add_parser("link", help="let a user act as an agent of a match (h1..h5, or a robot key)")
    link.add_argument("name")
    link.add_argument("--match", type=int, required=True)
    link.add_argument("--agent", required=True)
    link.set_defaults(func=_users_link)

    imports = sub.add_parser("import", help="import match data")
    imports_sub = imports.add_subparsers(dest="import_command", required=True)
    spl = imports_sub.add_parser("spl-status-csv", help="SPL GameController status messages (CSV) into a match's poses")
    spl.add_argument("paths", nargs="+", type=Path)
    spl.add_argument("--match", type=int, default=None, help="add to this match (default: a new match per file)")
    spl.add_argument("--name", default=None)
    spl.add_argument("--competition", default="RoboCup 2023")
    spl.add_argument("--home-team", type=int, default=5, help="the SPL team number whose robots are b1, b2, ... (default 5, B-Human)")
    spl.add_argument("--home-name", default="B-Human")
    spl.add_argument("--away-name", default="HTWK Robots")
    spl.set_defaults(func=_import_spl_status)

    recognition = sub.add_parser("recognition", help="plan recognition (thesis chapter 5)")
    rec_sub = recognition.add_subparsers(dest="recognition_command", required=True)
    evaluate = rec_sub.add_parser("evaluate", help="train and test on status-message CSVs, split by robot")
    evaluate.add_argument("--task", choices=["recognise", "anticipate", "role"], default="recognise")
    evaluate.add_argument("--train", nargs="+", type=Path, required=True)
    evaluate.add_argument("--test", nargs="+", type=Path, default=None)
    evaluate.add_argument("--folds", type=int, default=5)
    evaluate.add_argument("--margin", type=float, default=0.0, help="log-likelihood margin below which the answer is undecided")
    evaluate.add_argument("--home-team", type=int, default=5)
    evaluate.add_argument("--rule-set", default="thesis")
    evaluate.add_argument("--json", action="store_true")
    evaluate.set_defaults(func=_recognition_evaluate)
    train = rec_sub.add_parser("train", help="train the Markov chain on status-message CSVs and store it")
    train.add_argument("--train", nargs="+", type=Path, required=True)
    train.add_argument("--name", default="recognise")
    train.add_argument("--margin", type=float, default=2.0)
    train.add_argument("--home-team", type=int, default=5)
    train.add_argument("--rule-set", default="thesis")
    train.set_defaults(func=_recognition_train)

    tokens = sub.add_parser("tokens", help="bearer tokens for machines (a robot coach, a GameController bridge, scripts)")
    tokens_sub = tokens.add_subparsers(dest="tokens_command", required=True)
    create = tokens_sub.add_parser("create", help="make a token; it is printed on the last line, once")
    create.add_argument("name")
    create.add_argument("--user", default=None, help="act with this user's rights")
    create.add_argument("--match", type=int, default=None)
    create.add_argument("--agent", default=None, help="with --match: act as this agent of that match")
    create.set_defaults(func=_tokens_create)
    revoke = tokens_sub.add_parser("revoke", help="revoke every token of this name")
    revoke.add_argument("name")
    revoke.set_defaults(func=_tokens_revoke)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
