"""The monitor's hot modules read from their sources even where the set-up step compiled them (setup.py): the plain
Python baseline that bench/monitor.py measures the compiled fold against, in a child process of the same run."""

from __future__ import annotations

import importlib.abc
import importlib.util
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMPILED = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["touchline"]["compiled"]


class _FromSource(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        package, _, name = fullname.rpartition(".")
        if package == "webapp.monitor" and name in COMPILED:
            return importlib.util.spec_from_file_location(fullname, ROOT / "webapp" / "monitor" / f"{name}.py")
        return None


def read_monitor_from_source() -> None:
    """From now on, the compiled modules are imported from their .py files (call it before any is imported)."""
    if any(f"webapp.monitor.{name}" in sys.modules for name in COMPILED):
        raise RuntimeError("a monitor module was imported already")
    sys.meta_path.insert(0, _FromSource())
