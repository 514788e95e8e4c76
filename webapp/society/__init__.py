"""The OperA model of the SPL as data: one spec file per rule set, parsed and verified at load."""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

SPEC_DIR = Path(__file__).resolve().parent


@lru_cache
def rule_set_names() -> tuple[str, ...]:
    names = sorted(p.stem for p in SPEC_DIR.glob("*.yaml"))

    # The thesis's values are the default rule set; list it first, then the rule sets by their year.
    def year(name: str) -> str:
        found = re.search(r"\d{4}", name)
        return found.group(0) if found else ""

    return tuple(sorted(names, key=lambda n: (n != "thesis", year(n), n)))
