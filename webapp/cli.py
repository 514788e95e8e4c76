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
    with Session(engine) as session:
        match, created = load_demo(session)
        print(f"demo match {match.id} {'created' if created else 'already present'}: {match.name}")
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
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
