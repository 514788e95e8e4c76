import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from webapp.cli import build_parser, main


def test_db_upgrade_and_demo_from_the_command_line(db_url, monkeypatch, capsys):
    url = db_url
    monkeypatch.setenv("TOUCHLINE_DATABASE_URL", url)
    from webapp.settings import get_settings

    get_settings.cache_clear()
    try:
        assert main(["db", "upgrade"]) == 0
        assert main(["demo"]) == 0
        first = capsys.readouterr().out
        assert main(["demo"]) == 0
        again = capsys.readouterr().out
    finally:
        get_settings.cache_clear()
    from webapp.demo import DEMO_NAME, REAL_NAME

    for name in (DEMO_NAME, REAL_NAME):  # both demo matches are told of, made once, found the second time
        assert re.search(rf"demo match \d+ created: {re.escape(name)}$", first, re.M), first
        assert re.search(rf"demo match \d+ already present: {re.escape(name)}$", again, re.M), again
    from sqlmodel import Session, select

    from webapp.db import make_engine
    from webapp.models import Match

    engine = make_engine(url)
    with Session(engine) as session:  # the demo is in the store the URL names
        assert [m.name for m in session.exec(select(Match)).all()]
    engine.dispose()


def test_the_console_script_is_installed():
    exe = Path(sys.executable).with_name("touchline")
    assert exe.exists(), "pip install -e . should install the touchline console script"
    out = subprocess.run([str(exe), "--help"], capture_output=True, text=True, env={**os.environ}, check=True).stdout
    for command in ("serve", "db", "demo"):
        assert command in out


def test_unknown_commands_fail():
    with pytest.raises(SystemExit):
        build_parser().parse_args(["fly"])
