"""The answers of the read-only JSON routes, as typed models: the OpenAPI schema describes each one.

The match state has its own family (webapp.monitor.state); these are the social model, the interaction model,
the coach's beliefs, the monitor's coverage and the society itself.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field

from webapp.models import InteractionContractPublic
from webapp.society import sections as sec


class ContractInForce(BaseModel):
    agent: str
    role: str
    clauses: list[str] = Field(description="the contract's clauses, in the norm language")


class SocialModelPublic(BaseModel):
    """Thesis 3.5.2: the contracts in force at t, whether every role has one, and whether each is within its
    cardinality."""

    t: float
    contracts: list[ContractInForce]
    complete: bool
    missing_roles: list[str]
    fully_instantiated: bool
    under_filled: dict[str, str] = Field(description="role -> how its count falls outside its cardinality")
    unassigned_agents: list[str]
    findings: list[str]


class InteractionModelPublic(BaseModel):
    """Thesis 3.5.3: the interaction contracts, and whether every scene with a script has one."""

    contracts: list[InteractionContractPublic]
    complete: bool
    missing_scenes: list[str]
    scenes_with_scripts: list[str]


class ModelRef(BaseModel):
    id: int
    name: str


class RecognisedRole(BaseModel):
    role: str
    confidence: float
    beliefs: dict[str, float]
    needs: float
    until: float = Field(description="the end of the minute of play the role is read from")


class RobotBelief(BaseModel):
    behaviour: str = Field(description="the answer, or undecided when no behaviour's belief reaches `needs`")
    confidence: float = Field(description="the calibrated belief in the likeliest behaviour")
    likeliest: str
    beliefs: dict[str, float]
    needs: float = Field(description="the belief an answer needs")
    at: float = Field(description="the match time of the newest pose read")
    role: str | None = Field(None, description="the role its contract gives at t")
    recognised_role: RecognisedRole | None = None


class Suggestion(sec.Tactic):
    """The library's tactic for what the decided field players do."""

    counts: dict[str, int] = Field(description="how many decided field players do each behaviour")


class BeliefsPublic(BaseModel):
    t: float
    model: ModelRef
    role_model: ModelRef | None
    robots: dict[str, RobotBelief]
    roles_until: float | None = Field(
        None, description="in a stoppage, when play stopped: the roles are those of the minute of play before it"
    )
    suggestion: Suggestion | None


class CoverageItem(BaseModel):
    id: str
    text: str
    source: str
    monitored: bool
    why: str


class Permission(BaseModel):
    id: str
    text: str
    source: str
    holder: str
    form: str
    conditional: bool


class CoveragePublic(BaseModel):
    """What the monitor checks of the rule set, why not the rest, and how control data becomes acts."""

    rule_set: str
    items: list[CoverageItem]
    permissions: list[Permission]
    gamecontroller: dict[str, Any]


class ParameterPublic(BaseModel):
    value: float
    unit: str
    source: str


class OntologyPublic(sec.Ontology):
    is_part_of_closure: list[tuple[str, str]] = Field(description="isPartOf with what follows by transitivity")


class NormAnalysisPublic(sec.NormAnalysis):
    norm: dict[str, Any] | None = Field(description="the analysed norm: its text, semi-formal and formal print")  # type: ignore[assignment]


class SocietyPublic(BaseModel):
    """The OperA model of a rule set. Roles, groups, scenes and the norm library carry their norm texts in the
    spec's notation, semi-formally and formally."""

    rule_set: str
    title: str
    description: str
    extends: str | None
    source: str
    parameters: dict[str, ParameterPublic]
    identifiers: sec.Identifiers
    coordination: sec.Coordination
    facilitation_roles: sec.FacilitationRoles
    stakeholders: sec.Stakeholders
    ontology: OntologyPublic
    sets: sec.Sets
    roles: list[dict[str, Any]]
    groups: list[dict[str, Any]]
    dependencies: list[dict[str, Any]]
    scenes: list[dict[str, Any]]
    structures: sec.Structures
    role_evolution: sec.RoleEvolution
    formations: list[sec.Formation]
    norm_analysis: list[NormAnalysisPublic]
    norm_library: dict[str, Any]
    protocols: list[sec.Protocol]
    errata: list[sec.Erratum]


class RuleSetPublic(BaseModel):
    rule_set: str
    title: str
    extends: str | None


class FindingPublic(BaseModel):
    rule: str
    subject: str
    message: str
    source: str = Field(description="where to look: a thesis table or section, or a spec position")
    severity: str = Field(description="error, warning or info")
    admitted_by: str = Field("", description="the known gap of the spec that admits it, if any")


class VerificationPublic(BaseModel):
    """OM properties 1-4 (thesis 3.5.1) and the design checks, each finding with its source."""

    rule_set: str
    summary: dict[str, int]
    findings: list[FindingPublic]
