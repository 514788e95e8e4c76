from pathlib import Path

import pytest

from webapp.society import SPEC_DIR


@pytest.fixture
def broken_spec(tmp_path: Path):
    """Write a copy of the thesis spec with replacements; answer its path."""

    def make(*replacements: tuple[str, str]) -> Path:
        text = (SPEC_DIR / "thesis.yaml").read_text(encoding="utf-8")
        for old, new in replacements:
            assert old in text, f"fixture text not found in thesis.yaml: {old!r}"
            text = text.replace(old, new, 1)
        path = tmp_path / "broken.yaml"
        path.write_text(text, encoding="utf-8")
        return path

    return make
