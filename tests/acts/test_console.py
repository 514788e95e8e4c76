"""The console's rules: whom it records for, and what each argument of an act may be."""

from webapp.acts.console import acting_agent, choices
from webapp.auth.accounts import Principal
from webapp.models import Match, User
from webapp.society.spec import load_society

MATCH = Match(id=3, name="m", home_team="A", away_team="B")


def test_an_admin_chooses_the_agent_anyone_else_acts_as_their_own():
    admin = Principal(user=User(id=1, name="admin", password_hash="", is_admin=True), via="session")
    referee = Principal(user=User(id=2, name="referee", password_hash=""), via="session", links={3: "h1"})
    stranger = Principal(user=User(id=3, name="visitor", password_hash=""), via="session", links={4: "h2"})
    assert acting_agent(admin, MATCH, "h2") == "h2"
    assert acting_agent(referee, MATCH, "h2") == "h1"  # asking for another agent changes nothing
    assert acting_agent(stranger, MATCH, "h2") == ""  # linked in another match only: nobody here


def test_receivers_are_the_agents_enacting_a_role_then_the_groups():
    society = load_society("thesis")
    kinds = {"b1": "robot", "b2": "robot", "h1": "human", "h2": "human", "o1": "robot"}
    roles = {"b1": "goalkeeper", "h1": "h-ref"}
    found = choices(society, kinds, roles)
    assert found["robot"] == [("b1", "b1 (goalkeeper)"), ("b2", "b2"), ("o1", "o1")]
    assert [k for k, _ in found["agent"]] == ["b1", "b2", "h1", "h2", "o1"]
    receivers = [k for k, _ in found["receiver"]]
    assert receivers[:2] == ["b1", "h1"] and "b2" not in receivers and {"Robots", "society"} <= set(receivers)
