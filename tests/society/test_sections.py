"""The spec's descriptive sections are typed: a key the model does not know, or a value of the wrong shape, is a
load error that names the section and the path inside it; every mistake is reported, not only the first."""

import pytest

from webapp.society import SPEC_DIR
from webapp.society.spec import SpecError, load_path


def _broken(tmp_path, *changes: tuple[str, str]):
    text = (SPEC_DIR / "thesis.yaml").read_text()
    for old, new in changes:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / "thesis.yaml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_path(path)
    return info.value.problems


def test_a_misspelt_key_and_a_wrong_shape_are_both_named(tmp_path):
    problems = _broken(
        tmp_path,
        ("  switchable: [", "  switchabel: ["),
        ("  - id: offensive\n", "  - id: [offensive]\n"),
    )
    assert any(p.startswith("thesis.yaml: role_evolution.switchabel: ") and "xtra" in p for p in problems), problems
    assert any(p.startswith("thesis.yaml: formations[0].id: ") for p in problems), problems


def test_a_section_entry_without_its_identifier_is_refused(tmp_path):
    problems = _broken(tmp_path, ("    - id: coach-message\n", "    - description_id: coach-message\n"))
    assert any(p.startswith("thesis.yaml: norm_analysis.list[0].") for p in problems), problems
