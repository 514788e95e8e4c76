"""The set-up step compiles the monitor's hot modules with mypyc (setup.py), and a compiled module older than its
source is refused, not run."""

import importlib
import os
import shutil
import subprocess
import sys
import time
import tomllib
from importlib.machinery import EXTENSION_SUFFIXES
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
COMPILED = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["touchline"]["compiled"]
PURE = bool(os.environ.get("TOUCHLINE_PURE_PYTHON"))


@pytest.mark.skipif(PURE, reason="TOUCHLINE_PURE_PYTHON: built as plain Python on purpose")
def test_the_set_up_step_compiled_the_fold():
    for name in COMPILED:
        module = importlib.import_module(f"webapp.monitor.{name}")
        assert not str(module.__file__).endswith(".py"), f"webapp/monitor/{name}.py runs uncompiled: run `make setup`"


def test_a_compiled_module_older_than_its_source_is_refused(tmp_path):
    copy = tmp_path / "webapp"
    shutil.copytree(ROOT / "webapp", copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "monitor" / f"timeline{EXTENSION_SUFFIXES[0]}").write_bytes(b"stands for a compiled module")
    source = copy / "monitor" / "timeline.py"
    later = time.time() + 60
    os.utime(source, (later, later))
    run = subprocess.run(
        [sys.executable, "-c", "import webapp.monitor.timeline"],
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(tmp_path)},
        capture_output=True,
        text=True,
    )
    assert run.returncode != 0
    assert "timeline.py changed after it was compiled: run `make setup`" in run.stderr
