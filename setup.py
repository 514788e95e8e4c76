"""The monitor's fold, compiled with mypyc: the same typed modules, about 1.7 times as fast (bench/monitor.py).

The set-up step (`make setup`) builds the package a second time inside the project's environment, which has mypy
(with mypyc) and every library the modules' types name; an isolated build, without mypyc, leaves them as plain
Python. `TOUCHLINE_PURE_PYTHON=1` does that on purpose. webapp/monitor/__init__.py refuses a compiled module
that is older than its source.
"""

import os
import tomllib
from pathlib import Path

from setuptools import setup

with (Path(__file__).parent / "pyproject.toml").open("rb") as f:
    COMPILED = tomllib.load(f)["tool"]["touchline"]["compiled"]  # of webapp/monitor


def extensions() -> list:
    if os.environ.get("TOUCHLINE_PURE_PYTHON"):
        return []
    try:
        from mypyc.build import mypycify
    except ImportError:
        return []  # an isolated build: the set-up step builds again with mypyc
    return mypycify([f"webapp/monitor/{name}.py" for name in COMPILED], group_name="webapp.monitor.compiled")


setup(ext_modules=extensions())
