"""The organisation browser: every table of chapter 3 and appendices B-D, rendered from the spec."""

from fastapi import APIRouter, Query, Request

from webapp.errors import NotFound
from webapp.society import drawing, rule_set_names
from webapp.society.export import is_part_of_closure
from webapp.society.spec import Society, load_society
from webapp.society.verification import RULES, Finding, dependency_edges, summary, verify
from webapp.web.deps import NAV, render

router = APIRouter(prefix="/society")
NAV.append(("/society", "Society"))

RuleSet = Query("thesis", max_length=50)


def _society(rule_set: str) -> Society:
    if rule_set not in rule_set_names():
        raise NotFound(f"rule set '{rule_set}'")
    return load_society(rule_set)


def _page(request: Request, name: str, society: Society, **context):
    findings = verify(society)
    return render(
        request,
        name,
        society=society,
        rule_sets=rule_set_names(),
        P=society.param_display(),
        counts=summary(findings),
        **context,
    )


def finding_link(society: Society, f: Finding) -> str:
    """The page that shows a finding's subject."""
    q = f"?rule_set={society.rule_set}"
    head = f.subject.split(":")[0].split(".")[0].split("->")[0].split("/")[0].split("=")[0]
    if head in society.roles:
        return f"/society/roles/{head}{q}"
    if head in society.scenes:
        return f"/society/scenes/{head}{q}"
    if head in society.groups:
        return f"/society/groups{q}"
    if society.violation(head):
        return f"/society/norm-library{q}#{f.subject.split(':')[0]}"
    if f.rule.startswith("dependency") or f.rule.startswith("rsct"):
        return f"/society/dependencies{q}"
    if f.rule == "formations-valid":
        return f"/society/scenes{q}"
    return ""


def parameter_changes(society: Society) -> list[dict]:
    """The parameters a derived rule set changes or adds, against its base."""
    if not society.extends:
        return []
    base = load_society(society.extends).parameters
    return [
        {
            "name": n,
            "was": f"{base[n].value} {base[n].unit}" if n in base else "(new)",
            "now": f"{p.value} {p.unit}",
            "source": p.source,
        }
        for n, p in society.parameters.items()
        if n not in base or base[n].value != p.value or base[n].unit != p.unit
    ]


@router.get("")
def overview(request: Request, rule_set: str = RuleSet):
    society = _society(rule_set)
    return _page(request, "society/overview.html", society, changes=parameter_changes(society))


@router.get("/roles")
def roles(request: Request, rule_set: str = RuleSet):
    return _page(request, "society/roles.html", _society(rule_set))


@router.get("/roles/{role_id}")
def role(request: Request, role_id: str, rule_set: str = RuleSet):
    society = _society(rule_set)
    if role_id not in society.roles:
        raise NotFound(f"role '{role_id}'")
    from webapp.society.verification import scene_roles

    scenes = [s for s in society.scenes.values() if role_id in scene_roles(society, s)]
    return _page(request, "society/role.html", society, role=society.roles[role_id], scenes=scenes)


@router.get("/groups")
def groups(request: Request, rule_set: str = RuleSet):
    return _page(request, "society/groups.html", _society(rule_set))


@router.get("/dependencies")
def dependencies(request: Request, rule_set: str = RuleSet):
    society = _society(rule_set)
    edges = dependency_edges(society)
    svg = drawing.dependency_graph(list(society.roles), edges)
    return _page(
        request,
        "society/dependencies.html",
        society,
        svg=svg,
        edges=edges,
        omitted=society.dependency_graph.omitted_objectives,
    )


@router.get("/scenes")
def scenes(request: Request, rule_set: str = RuleSet):
    return _page(request, "society/scenes.html", _society(rule_set))


@router.get("/scenes/{scene_id}")
def scene(request: Request, scene_id: str, rule_set: str = RuleSet):
    society = _society(rule_set)
    if scene_id not in society.scenes:
        raise NotFound(f"scene '{scene_id}'")
    s = society.scenes[scene_id]
    svg = drawing.pattern_graph(s.pattern.tree, list(s.landmarks)) if s.pattern else ""
    return _page(request, "society/scene.html", society, scene=s, svg=svg)


@router.get("/norm-library")
def norm_library(request: Request, rule_set: str = RuleSet):
    return _page(request, "society/library.html", _society(rule_set))


@router.get("/norm-analysis")
def norm_analysis(request: Request, rule_set: str = RuleSet):
    return _page(request, "society/analysis.html", _society(rule_set))


@router.get("/ontology")
def ontology(request: Request, rule_set: str = RuleSet):
    society = _society(rule_set)
    direct = [[a, b] for a, b in society.ontology.is_part_of]
    return _page(request, "society/ontology.html", society, closure=sorted(is_part_of_closure(society)), direct=direct)


@router.get("/parameters")
def parameters(request: Request, rule_set: str = RuleSet):
    society = _society(rule_set)
    overridden = []
    if society.extends:
        base = load_society(society.extends)
        overridden = [n for n, p in society.parameters.items() if base.parameters.get(n) != p]
    return _page(request, "society/parameters.html", society, overridden=overridden)


@router.get("/verification")
def verification(request: Request, rule_set: str = RuleSet):
    society = _society(rule_set)
    findings = [(f, finding_link(society, f)) for f in verify(society)]
    return _page(
        request, "society/verification.html", society, findings=findings, rules={k: v[0] for k, v in RULES.items()}
    )
