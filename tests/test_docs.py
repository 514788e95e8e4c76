"""The README and the pages of docs/ are the front door: every page the README links exists, and every shell block
marked `sh runnable` runs as written, from the project's root, so a documented command cannot drift."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```sh runnable\n(.*?)^```", re.M | re.S)


def _blocks() -> list[tuple[str, int, str]]:
    return [
        (page.relative_to(ROOT).as_posix(), n, m.group(1))
        for page in PAGES
        for n, m in enumerate(BLOCK.finditer(page.read_text()), 1)
    ]


def test_every_page_the_readme_links_exists_and_the_readme_stays_short():
    readme = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(((?:docs/)[^)#]+)\)", readme)
    assert {"docs/society.md", "docs/monitor.md", "docs/recognition.md", "docs/testing.md"} <= set(links)
    assert [link for link in links if not (ROOT / link).exists()] == []
    assert len(readme.splitlines()) <= 160  # a front door, not the manual


def test_there_are_runnable_blocks_in_the_readme_and_in_docs():
    places = {page for page, _, _ in _blocks()}
    assert "README.md" in places and any(p.startswith("docs/") for p in places)


@pytest.mark.parametrize(("page", "n", "script"), _blocks(), ids=lambda v: v if isinstance(v, str) else str(v))
def test_a_runnable_block_runs(page, n, script, tmp_path):
    done = subprocess.run(
        ["bash", "-euo", "pipefail", "-c", script], cwd=ROOT, capture_output=True, text=True, timeout=300,
        env={"PATH": "/usr/bin:/bin", "HOME": str(tmp_path), "TMPDIR": str(tmp_path),
             "TOUCHLINE_DATABASE_URL": f"sqlite:///{tmp_path / 'docs.db'}"},
    )  # fmt: skip
    assert done.returncode == 0, f"{page}, block {n}: {done.stdout[-1500:]}{done.stderr[-3000:]}"
