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
    # X-Forwarded-For names the client only behind a proxy the operator names: otherwise anyone could pick the
    # address the login throttle counts (uvicorn would trust it from 127.0.0.1 by default)
    trusted = settings.forwarded_allow_ips
    uvicorn.run(
        create_app(settings, migrate=False),
        host=host,
        port=port,
        log_level=args.log_level,
        proxy_headers=bool(trusted),
        forwarded_allow_ips=trusted or None,
    )
    return 0


def _db_upgrade(args) -> int:
    from webapp.db import upgrade

    settings = get_settings()
    upgrade(settings.database_url, args.revision)
    print(f"database at {args.revision}: {settings.database_url}")
    return 0


def _demo(args) -> int:
    from webapp.db import make_engine, upgrade
    from webapp.demo import load_demo_matches

    settings = get_settings()
    upgrade(settings.database_url)
    engine = make_engine(settings.database_url)
    import os

    from webapp.demo import DEFAULT_DEMO_PASSWORD, DEMO_USERS, load_demo_users

    password = os.environ.get("TOUCHLINE_DEMO_PASSWORD", DEFAULT_DEMO_PASSWORD)
    with Session(engine) as session:
        matches = load_demo_matches(session)
        made = load_demo_users(session, matches[0][0], password)
        for match, created in matches:
            print(f"demo match {match.id} {'created' if created else 'already present'}: {match.name}")
        if made:
            print(
                f"demo accounts {', '.join(made)} with the password {password!r} (set TOUCHLINE_DEMO_PASSWORD "
                "to choose another)"
            )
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
        print(
            json.dumps(
                {"rule_set": society.rule_set, "summary": counts, "findings": [f.as_dict() for f in findings]}, indent=2
            )
        )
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
            print(exc.problems[0]["msg"] if isinstance(exc, InputError) and exc.problems else str(exc), file=sys.stderr)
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
    scope = (
        f"acts as {args.agent} in match {args.match}"
        if args.agent
        else (f"acts as user {args.user}" if user else "reads only")
    )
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
    from pydantic import ValidationError

    from webapp import store
    from webapp.errors import InputError, NotFound
    from webapp.ingest import spl_status
    from webapp.models import MatchCreate
    from webapp.society.spec import load_society

    with _session() as session:
        for path in args.paths:
            if not path.exists():
                print(f"no such file: {path}", file=sys.stderr)
                return 2
            # The whole file is read and held against the rules first: a file refused makes no match and
            # changes none.
            try:
                rows = spl_status.read(path)
                target = store.get_match(session, args.match) if args.match is not None else None
                data = (
                    MatchCreate(
                        name=args.name or f"{path.stem} ({path.parent.name})"[:200],
                        competition=args.competition,
                        home_team=args.home_name,
                        away_team=args.away_name,
                        rule_set=args.rule_set,
                    )
                    if target is None
                    else None
                )
                rule_set = target.rule_set if target is not None else data.rule_set if data is not None else ""
                spl_status.check(rows, load_society(rule_set))
                start = spl_status.half_start(session, target, args.half) if target is not None else 0.0
                if target is None and args.half == 2:
                    start = float(spl_status.HALF_SECONDS)
                if target is not None:
                    spl_status.not_imported(session, target, spl_status.poses(rows, args.home_team, start=start))
            except NotFound:
                print(f"no match {args.match}", file=sys.stderr)
                return 2
            except ValidationError as exc:
                problems = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())
                print(f"{path}: refused: {problems}", file=sys.stderr)
                return 2
            except (ValueError, OSError) as exc:  # Refused, with the line and the reason
                print(f"{path}: refused: {exc}", file=sys.stderr)
                return 2
            if target is not None:
                match = target
            else:
                assert data is not None  # made above whenever there is no target
                match = spl_status.open_match(session, data)

            def progress(done: int, total: int, name: str = path.name) -> None:
                print(f"  {name}: {done}/{total} poses ({100 * done // total} %)", flush=True)

            try:
                done = spl_status.import_into(
                    session, rows, match, args.home_team, args.match is None, progress, start=start
                )
            except (InputError, ValueError) as exc:  # a race with another writer: the states and first poses go
                problems = (  # in one transaction, so nothing of them is kept
                    "; ".join(f"{'.'.join(map(str, p['loc']))}: {p['msg']}" for p in exc.problems)
                    if isinstance(exc, InputError)
                    else str(exc)
                )
                print(f"{path}: refused: {problems}", file=sys.stderr)
                return 2
            print(
                f"imported {done.poses} poses and {done.states} game-state changes from {path} "
                f"into match {match.id} ({match.name})"
            )
            for change in done.left:
                print(f"  at {change.t:.1f} s not recorded: {change.why}", file=sys.stderr)
    return 0


def _import_gc3_log(args) -> int:
    """GameController 3 logs into matches (webapp.gc3log): one match per log, or into --match."""
    from webapp import store
    from webapp.errors import InputError, NotFound
    from webapp.gc3log.importer import LogRefused, import_log

    with _session() as session:
        for path in args.paths:
            if not path.is_file():
                print(f"no such file: {path}", file=sys.stderr)
                return 2
            try:
                target = store.get_match(session, args.match) if args.match is not None else None
            except NotFound:
                print(f"no match {args.match}", file=sys.stderr)
                return 2

            def progress(read: int, line: int, name: str = path.name) -> None:
                print(f"  {name}: {read} entries read (line {line})", flush=True)

            print(f"importing {path} ...", flush=True)
            try:
                match, summary = import_log(session, path, target, args.rule_set, progress)
            except (LogRefused, InputError, ValueError, OSError) as exc:
                print(f"{path}: refused: {exc}", file=sys.stderr)
                return 2
            counts = summary["entries"]
            print(
                f"imported {path.name} into match {match.id} ({match.name}, {match.rule_set}): "
                f"{summary['events']} events from {counts.get('gameState', 0)} game states and "
                f"{counts.get('action', 0)} actions, {summary['poses']} poses; "
                f"{summary['damaged']} entries skipped, {summary['found']} differences from the monitor, "
                f"{len(summary['parameters'])} of the log's parameters not the rule set's"
            )
            for differs in summary["parameters"]:
                print(f"  {differs['what']}")
            for damage in summary["damage"][:20]:
                print(f"  skipped at line {damage['line']}: {damage['what']}", file=sys.stderr)
            for finding in summary["findings"][:20]:
                print(f"  line {finding['line']} (t={finding['t']:.1f} s): {finding['what']}", file=sys.stderr)
    return 0


def _import_tracking(args) -> int:
    from webapp import store
    from webapp.ingest import tracking
    from webapp.models import MatchCreate, MatchStatus

    if not args.raw.exists():
        print(f"no such file: {args.raw}", file=sys.stderr)
        return 2
    from webapp.society.spec import load_society

    _, length, width = _field(args.rule_set)
    params = load_society(args.rule_set).parameters
    try:
        recording = tracking.read(
            args.provider,
            args.raw,
            args.meta,
            length,
            width,
            sample_rate=args.sample_rate,
            limit=args.limit,
            progress=lambda done, total: print(f"  read {done}/{total} frames", flush=True),
            border=params["borderStrip"].value if "borderStrip" in params else 0.0,
        )
    except (FileNotFoundError, ValueError) as exc:  # read and checked whole before a match is made
        print(str(exc), file=sys.stderr)
        return 2
    with _session() as session:
        if args.match is not None:
            match = store.get_match(session, args.match)
        else:
            match = store.create_match(
                session,
                MatchCreate(
                    name=args.name or f"{recording.home} vs {recording.away} ({args.provider})",
                    competition=args.competition,
                    home_team=recording.home,
                    away_team=recording.away,
                    rule_set=args.rule_set,
                    status=MatchStatus.finished,
                ),
            )

        def progress(done: int, total: int) -> None:
            print(f"  stored {done}/{total} poses ({100 * done // max(1, total)} %)", flush=True)

        n = tracking.import_recording(session, recording, match, progress)
        print(
            f"imported {n} poses of {len(recording.players)} players from {args.raw} into match {match.id} "
            f"({match.name})"
        )
    return 0


def _task_windows(task: str, specs: list[str], args, goal_x: float, length: float, width: float, progress) -> list:
    from webapp.recognition.results import task_windows

    return task_windows(task, specs, goal_x, length, width, progress, args.home_team, args.provider, frames=args.frames)


def _train_and_test_windows(
    args, goal_x: float, length: float, width: float, progress
) -> tuple[list, list | None] | None:
    """The windows of --train (and --test, when given); None, with the reason on stderr, when a recording is
    missing or --train gives fewer than two classes to learn."""
    try:
        train = _task_windows(args.task, args.train, args, goal_x, length, width, progress)
        test_specs = getattr(args, "test", None)
        test = _task_windows(args.task, test_specs, args, goal_x, length, width, progress) if test_specs else None
    except FileNotFoundError as exc:
        print(str(exc), file=sys.stderr)
        return None
    except ValueError as exc:  # a recording that is not what its name says: a status-message CSV without rows, ...
        print(f"a recording cannot be read: {exc}", file=sys.stderr)
        return None
    if len({w.label for w in train}) < 2:
        print(
            f"--train: the recordings give {len(train)} labelled windows of fewer than two classes; nothing to learn",
            file=sys.stderr,
        )
        return None
    return train, test


def _field(rule_set: str) -> tuple[float, float, float]:
    from webapp.society.spec import load_society

    params = load_society(rule_set).parameters
    return params["fieldLength"].value / 2, params["fieldLength"].value, params["fieldWidth"].value


def _recognition_evaluate(args) -> int:
    import json

    from webapp.recognition import evaluate as ev
    from webapp.recognition import report as pages
    from webapp.recognition import results

    goal_x, length, width = _field(args.rule_set)
    found = _train_and_test_windows(args, goal_x, length, width, sys.stderr)
    if found is None:
        return 2
    train, test = found
    report = ev.run(
        args.task,
        train,
        goal_x,
        length,
        width,
        test=test,
        folds=args.folds,
        progress=lambda what: print(f"evaluating: {what}", file=sys.stderr, flush=True),
        by_time=test is None and results.one_half(args.train),
    )
    report["recordings"] = {"train": args.train, "test": args.test or []}
    if args.report:
        args.report.mkdir(parents=True, exist_ok=True)
        stem = args.report / f"recognition-{args.task}"
        stem.with_suffix(".json").write_text(json.dumps(report, indent=2))
        stem.with_suffix(".html").write_text(pages.render(report))
        print(f"wrote {stem}.json and {stem}.html", file=sys.stderr)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(pages.summary(report))
    return 0


def _recognition_table(args) -> int:
    from webapp.recognition import results

    goal_x, length, width = _field(args.rule_set)
    if not Path(args.spl).exists():
        print(f"{args.spl} is missing: the SPL rows need the shared first half", file=sys.stderr)
        return 2
    lines = []
    for row in results.rows(args.spl, None if args.no_skillcorner else results.SKILLCORNER):
        print(f"evaluating {row.label} on {row.recording}", file=sys.stderr, flush=True)
        report = results.evaluate_row(row, goal_x, length, width, lambda what: None)
        lines.append(results.markdown_row(row, report))
    if args.no_skillcorner and args.write:
        kept = results.stated(args.write).get("role (4 classes)")
        lines += [kept] if kept else []
    made = results.table(lines)
    if args.write:
        results.write(args.write, made)
        print(f"wrote the table into {args.write}", file=sys.stderr)
    print(made)
    return 0


def _recognition_train(args) -> int:
    from webapp.recognition import online

    goal_x, length, width = _field(args.rule_set)
    windows = _train_and_test_windows(args, goal_x, length, width, sys.stdout)
    if windows is None:
        return 2
    found, _ = windows
    trained = online.train(args.task, found, goal_x, length, width)
    with _session() as session:
        row = online.store_model(session, args.name or args.task, args.task, trained, found, list(args.train))
    print(f"model {row.id} ({row.name}, {row.task}) trained on {len(found)} windows: {row.training['labels']}")
    print(f"it is the {trained.chosen['why']}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from webapp.ingest.tracking import PROVIDERS as TRACKING_PROVIDERS

    parser = argparse.ArgumentParser(
        prog="touchline", description="Touchline: RoboCup SPL matches as an OperA organisation."
    )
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
    spl.add_argument(
        "--home-team", type=int, default=5, help="the SPL team number whose robots are b1, b2, ... (default 5, B-Human)"
    )
    spl.add_argument("--home-name", default="B-Human")
    spl.add_argument("--away-name", default="HTWK Robots")
    spl.add_argument(
        "--rule-set",
        default="spl-2023",
        help="the rules the match was played under (default spl-2023: GameController 3's data)",
    )
    spl.add_argument(
        "--half",
        type=int,
        choices=(1, 2),
        default=1,
        help="which half the file records (2: it begins after what the match holds of the first, 600 s at least)",
    )
    spl.set_defaults(func=_import_spl_status)

    gc3 = imports_sub.add_parser(
        "gc3-log",
        help="GameController 3 logs and the HSL GameController's (log_<date>_<time>_<Home>_<Away>.yaml), a match each",
    )
    gc3.add_argument("paths", nargs="+", type=Path)
    gc3.add_argument("--match", type=int, default=None, help="import into this match (default: a new match per log)")
    gc3.add_argument(
        "--rule-set", default=None, help="the rules to judge by (default: the ones the log's GameController applies)"
    )
    gc3.set_defaults(func=_import_gc3_log)

    tracking = imports_sub.add_parser(
        "tracking", help="tracking data kloppy reads (SkillCorner, TRACAB, ...) into a match's poses"
    )
    tracking.add_argument("raw", type=Path, help="the raw tracking data file")
    tracking.add_argument("--provider", choices=TRACKING_PROVIDERS, default="skillcorner")
    tracking.add_argument(
        "--meta", type=Path, default=None, help="the meta-data file (default: found beside the raw file)"
    )
    tracking.add_argument("--match", type=int, default=None, help="add to this match (default: a new match)")
    tracking.add_argument("--name", default=None)
    tracking.add_argument("--competition", default="")
    tracking.add_argument(
        "--rule-set", default="thesis", help="whose field the pitch is scaled onto (default thesis: 9000 x 6000 mm)"
    )
    tracking.add_argument(
        "--sample-rate", type=float, default=None, help="keep this share of the frames (kloppy's sample_rate)"
    )
    tracking.add_argument("--limit", type=int, default=None, help="read at most this many frames")
    tracking.set_defaults(func=_import_tracking)

    recognition = sub.add_parser("recognition", help="plan recognition (thesis chapter 5)")
    rec_sub = recognition.add_subparsers(dest="recognition_command", required=True)
    recording_help = (
        "recordings: SPL status-message CSVs (*.csv), tracking raw-data files (meta data beside them) or "
        "kloppy:skillcorner (the open-data match in kloppy's wheel)"
    )
    evaluate = rec_sub.add_parser(
        "evaluate", help="train and test on recordings, split by player; JSON and a page with plots"
    )
    evaluate.add_argument("--task", choices=["recognise", "anticipate", "role"], default="recognise")
    evaluate.add_argument("--train", nargs="+", required=True, help=recording_help)
    evaluate.add_argument(
        "--test", nargs="+", default=None, help="test on these (default: 80/20 and k-fold splits of --train by player)"
    )
    evaluate.add_argument("--folds", type=int, default=5)
    evaluate.add_argument(
        "--provider", choices=TRACKING_PROVIDERS, default="skillcorner", help="the format of tracking files"
    )
    evaluate.add_argument("--frames", type=int, default=None, help="read only this many frames of each tracking file")
    evaluate.add_argument(
        "--home-team", type=int, default=5, help="SPL CSVs: the team number whose robots are b1, b2, ..."
    )
    evaluate.add_argument("--rule-set", default="thesis")
    evaluate.add_argument(
        "--report",
        type=Path,
        default=Path("reports"),
        help="write recognition-<task>.json and .html here (default reports/)",
    )
    evaluate.add_argument("--json", action="store_true", help="print the JSON report instead of the summary")
    evaluate.set_defaults(func=_recognition_evaluate)
    table = rec_sub.add_parser(
        "table", help="evaluate every task on the shared recordings and make docs/recognition.md's results table"
    )
    table.add_argument("--spl", default="../shared/data/spl-rc2023-bhuman-htwk/first-half.csv")
    table.add_argument("--no-skillcorner", action="store_true", help="keep the page's SkillCorner row as it is")
    table.add_argument(
        "--write",
        type=Path,
        default=None,
        help="put the table into this page (docs/recognition.md) between its markers",
    )
    table.add_argument("--rule-set", default="thesis")
    table.set_defaults(func=_recognition_table)
    train = rec_sub.add_parser("train", help="train the product's Markov chain on recordings and store it")
    train.add_argument("--task", choices=["recognise", "role"], default="recognise")
    train.add_argument("--train", nargs="+", required=True, help=recording_help)
    train.add_argument("--name", default=None)
    train.add_argument("--provider", choices=TRACKING_PROVIDERS, default="skillcorner")
    train.add_argument("--frames", type=int, default=None, help="read only this many frames of each tracking file")
    train.add_argument("--home-team", type=int, default=5)
    train.add_argument("--rule-set", default="thesis")
    train.set_defaults(func=_recognition_train)

    tokens = sub.add_parser(
        "tokens", help="bearer tokens for machines (a robot coach, a GameController bridge, scripts)"
    )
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
