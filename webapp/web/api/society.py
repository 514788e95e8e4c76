from fastapi import APIRouter, Query

from webapp.answers import RuleSetPublic, SocietyPublic, VerificationPublic
from webapp.errors import InputError
from webapp.society import rule_set_names
from webapp.society.export import society_json, verification_json
from webapp.society.spec import Society, load_society

router = APIRouter(prefix="/society", tags=["society"])


def society_for(rule_set: str, loc=("query", "rule_set")) -> Society:
    if rule_set not in rule_set_names():
        raise InputError.at(
            list(loc), f"unknown rule set '{rule_set}'; known: {', '.join(rule_set_names())}", "unknown_rule_set"
        )
    return load_society(rule_set)


@router.get("", response_model=SocietyPublic)
def get_society(rule_set: str = Query("thesis", max_length=50)) -> dict:
    """The whole OperA model of a rule set: roles, groups, dependencies, scenes, norms, parameters."""
    return society_json(society_for(rule_set))


@router.get("/verification", response_model=VerificationPublic)
def get_verification(rule_set: str = Query("thesis", max_length=50)) -> dict:
    """The verification report: OM properties 1-4 (thesis 3.5.1) and design checks, each finding with its source."""
    return verification_json(society_for(rule_set))


@router.get("/rule-sets", response_model=list[RuleSetPublic])
def list_rule_sets() -> list[dict]:
    return [
        {"rule_set": n, "title": load_society(n).title, "extends": load_society(n).extends} for n in rule_set_names()
    ]
