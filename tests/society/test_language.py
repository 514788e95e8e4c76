"""The norm language: parsing, errors with positions, and both printers."""

import pytest

from webapp.society import SPEC_DIR
from webapp.society import language as lang
from webapp.society.spec import SpecError, load_path, load_society

PARSERS = {"norm": lang.parse_norm, "formula": lang.parse_formula, "pattern": lang.parse_pattern}


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014"])
def test_every_text_in_the_spec_round_trips(rule_set):
    society = load_society(rule_set)
    assert len(society.texts) > 250
    for text in society.texts:
        printed = text.semiformal()
        assert PARSERS[text.kind](printed) == text.tree, f"{text.at}: {text.text} printed as {printed}"
        formal = text.formal()
        assert "OBLIGED" not in formal and "DONE(" not in formal and " AND " not in formal


def test_the_tree_of_a_conditional_obligation():
    tree = lang.parse_norm(
        "IF DONE(h-ref, decide-penalty(b, Pushing, P)) THEN OBLIGED(a-ref, apply-penalty(b, P) BEFORE $applyDeadline)"
    )
    assert isinstance(tree, lang.Conditional)
    assert tree.condition == lang.Done(
        lang.Name("h-ref"), lang.Atom("decide-penalty", (lang.Name("b"), lang.Name("Pushing"), lang.Name("P")))
    )
    assert (
        tree.norm.modality == "OBLIGED" and tree.norm.kind == "O" and tree.norm.deadline == lang.Param("applyDeadline")
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "PROHIBITED(goalkeeper, move(goalkeeper, NOT (bipedal AND human-like)))",
            "F_goalkeeper(move(goalkeeper, ¬(bipedal ∧ human-like)))",
        ),
        (
            "IF DONE(goalkeeper, receive(goalkeeper, coach, Msg)) THEN OBLIGED(goalkeeper, apply(Msg))",
            "D_goalkeeper receive(goalkeeper, coach, Msg) → O_goalkeeper(apply(Msg))",
        ),
        (
            "forall i in Reas: IF DONE(i, in(Ball, ownPenaltyArea)) AND DONE(goalkeeper, in(goalkeeper, "
            "ownPenaltyArea)) THEN PERMITTED(goalkeeper, hold(ball, < 10s))",
            "∀i ∈ Reas: D_i in(Ball, ownPenaltyArea) ∧ D_goalkeeper in(goalkeeper, ownPenaltyArea) → "
            "P_goalkeeper(hold(ball, < 10s))",
        ),
        ("OBLIGED(a-ref, apply-penalty(b, P) BEFORE 10sec)", "O_a-ref(apply-penalty(b, P) ≤ 10sec)"),
        ("PERMITTED(x, y >= 2)", "P_x(y ≥ 2)"),
    ],
)
def test_formal_printer_matches_the_thesis_notation(text, expected):
    # Table B.9 is the thesis's own formal version of the goalkeeper.
    assert lang.formal(lang.parse_norm(text)) == expected


def test_formal_html_puts_holders_in_subscripts_and_escapes():
    html = lang.formal(lang.parse_norm("OBLIGED(h-ref, x < 3)"), html=True)
    assert html == "O<sub>h-ref</sub>(x &lt; 3)"


def test_unicode_quantifiers_read_like_ascii_ones():
    assert lang.parse_norm("∀b ∈ Robots: PROHIBITED(b, push(b))") == lang.parse_norm(
        "forall b in Robots: PROHIBITED(b, push(b))"
    )


def test_precedence_and_parentheses():
    a = lang.parse_formula("NOT (A AND B) OR C")
    assert a == lang.Or((lang.Not(lang.And((lang.Name("A"), lang.Name("B")))), lang.Name("C")))
    assert lang.semiformal(a) == "NOT (A AND B) OR C"
    nested = lang.parse_formula("A AND (B AND C)")
    assert lang.semiformal(nested) == "A AND (B AND C)" and lang.parse_formula(lang.semiformal(nested)) == nested
    p = lang.parse_pattern("l1 BEFORE (l2 OR l3)")
    assert p == lang.PBefore((lang.PRef("l1"), lang.POr((lang.PRef("l2"), lang.PRef("l3")))))
    assert lang.formal(p) == "l1 ≤ l2 ∨ l3"
    assert lang.parse_pattern("l1 BEFORE l2 OR l3") == p  # OR binds tighter than BEFORE


@pytest.mark.parametrize(
    ("text", "line", "column", "reason"),
    [
        ("OBLIGED(coach", 1, 14, "ends too early"),
        ("OBLIGED(coach, x @ y)", 1, 18, "unexpected character '@'"),
        ("OBLIGE(coach, x)", 1, 1, "unexpected OBLIGE"),
        ("IF DONE(a, b)\nTHEN OBLIGED(c d)", 2, 16, "unexpected d"),
        ("OBLIGED(coach, x) AND", 1, 22, "ends too early"),
    ],
)
def test_parse_errors_name_line_column_and_reason(text, line, column, reason):
    with pytest.raises(lang.NormSyntaxError) as info:
        lang.parse_norm(text)
    assert (info.value.line, info.value.column) == (line, column)
    assert reason in info.value.reason


def test_a_mistake_in_the_spec_file_is_reported_with_file_line_and_column(broken_spec):
    path = broken_spec(
        (
            '"PROHIBITED(coach, communicate(coach, Robots, direct))"',
            '"PROHIBITED(coach, communicate(coach, Robots direct))"',
        )
    )
    with pytest.raises(SpecError) as info:
        load_path(path)
    lines = path.read_text().splitlines()
    row = next(i for i, line in enumerate(lines, 1) if "Robots direct))" in line)
    column = lines[row - 1].index("direct") + 1
    assert info.value.problems == [
        f"broken.yaml:{row}:{column}: role coach norms[2]: unexpected direct; "
        "expected '(', ')', ',', ']', '}', AND, BEFORE, OR, …"
    ]


def test_an_unknown_parameter_is_a_load_error_at_its_place(broken_spec):
    path = broken_spec(("hold(ball, < $ballHoldingMax)", "hold(ball, < $ballHoldMax)"))
    with pytest.raises(SpecError) as info:
        load_path(path)
    (problem,) = info.value.problems
    lines = path.read_text().splitlines()
    row = next(i for i, line in enumerate(lines, 1) if "$ballHoldMax" in line)
    assert problem.startswith(f"broken.yaml:{row}:{lines[row - 1].index('$ballHoldMax') + 1}: ")
    assert "unknown parameter $ballHoldMax" in problem


def test_a_multi_line_text_maps_positions_to_its_own_line(tmp_path):
    spec = tmp_path / "thesis.yaml"
    text = (SPEC_DIR / "thesis.yaml").read_text()
    text = text.replace(
        '      - "PERMITTED(coach, have-clothes(anyColor, anyPattern))"',
        "      - PERMITTED(coach,\n        have-clothes(anyColor anyPattern))",
    )
    spec.write_text(text)
    with pytest.raises(SpecError) as info:
        load_path(spec)
    lines = text.splitlines()
    row = next(i for i, line in enumerate(lines, 1) if "have-clothes(anyColor anyPattern))" in line)
    assert info.value.problems[0].startswith(f"thesis.yaml:{row}:{lines[row - 1].index('anyPattern') + 1}:")
