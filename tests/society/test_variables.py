"""One definition of a variable (thesis 3.1.3), and everything that reads norms uses it."""

import pytest

from webapp.monitor.matching import Matcher
from webapp.society import language as lang
from webapp.society.spec import load_society


def test_what_is_a_variable():
    society = load_society("thesis")
    assert society.is_variable("B") and society.is_variable("Msg")  # capitalised
    assert society.is_variable("b")  # lowercase, and no name the society gives a meaning
    assert not society.is_variable("b3") and not society.is_variable("h1")  # agent keys
    assert not society.is_variable("ball") and not society.is_variable("standardRemovalPenalty")  # constants
    assert not society.is_variable("Robots") and not society.is_variable("FP")  # a role set, a group
    assert not society.is_variable("attacker")  # a role
    assert society.is_variable("i", {"i"}) and not society.is_variable("attacker", {"attacker"})


@pytest.mark.parametrize("rule_set", ["thesis", "spl-2023"])
def test_the_monitor_reads_every_name_of_the_spec_as_the_society_does(rule_set):
    society = load_society(rule_set)
    matcher = Matcher(society)
    names = {n.text for t in society.texts for n in lang.walk(t.tree) if isinstance(n, lang.Name)}
    assert len(names) > 100
    assert {n for n in names if matcher.is_var(n, frozenset())} == {n for n in names if society.is_variable(n)}
    assert any(society.is_variable(n) for n in names) and not all(society.is_variable(n) for n in names)
