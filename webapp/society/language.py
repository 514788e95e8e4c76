"""The norm language (thesis 3.1): a lark parser for the semi-formal notation, its tree, and two printers.

`parse_norm`, `parse_formula` and `parse_pattern` read text; `semiformal` prints a tree back to the same
notation (so `parse(semiformal(tree)) == tree`), `formal` prints the LCR notation (O_a, F_a, P_a, D_a, ≤).
Parentheses are not kept in the tree (the printers put back exactly those that precedence needs); square
brackets are kept, because the thesis writes them as a notation of their own ([Msg-Requirements]).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from functools import lru_cache
from html import escape
from pathlib import Path

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

GRAMMAR = Path(__file__).with_name("norms.lark")

# ---------------------------------------------------------------------------------------------- tree


@dataclass(frozen=True)
class Name:
    text: str


@dataclass(frozen=True)
class Str:
    text: str


@dataclass(frozen=True)
class Number:
    text: str

    @property
    def value(self) -> float:
        return float(self.text)


UNIT_SECONDS = {"ms": 0.001, "s": 1.0, "sec": 1.0, "min": 60.0}


@dataclass(frozen=True)
class Duration:
    amount: str
    unit: str

    @property
    def seconds(self) -> float:
        return float(self.amount) * UNIT_SECONDS[self.unit]


@dataclass(frozen=True)
class Param:
    name: str


Value = Number | Duration | Param


@dataclass(frozen=True)
class Bound:
    op: str
    value: Value


@dataclass(frozen=True)
class Atom:
    pred: str
    args: tuple = ()


@dataclass(frozen=True)
class Done:
    agent: object
    form: object


@dataclass(frozen=True)
class Not:
    form: object


@dataclass(frozen=True)
class And:
    items: tuple


@dataclass(frozen=True)
class Or:
    items: tuple


@dataclass(frozen=True)
class Compare:
    op: str
    left: object
    right: object


@dataclass(frozen=True)
class Bracket:
    inner: object


@dataclass(frozen=True)
class SetOf:
    items: tuple


@dataclass(frozen=True)
class Quantified:
    kind: str  # forall | exists
    var: str
    domain: object
    body: object


# norms


@dataclass(frozen=True)
class Deontic:
    modality: str  # OBLIGED | PERMITTED | FORBIDDEN | PROHIBITED (as written; FORBIDDEN == PROHIBITED)
    holder: object
    form: object
    deadline: object | None = None

    @property
    def kind(self) -> str:
        return {"OBLIGED": "O", "PERMITTED": "P", "FORBIDDEN": "F", "PROHIBITED": "F"}[self.modality]


@dataclass(frozen=True)
class Conditional:
    condition: object
    norm: object


@dataclass(frozen=True)
class NormAnd:
    items: tuple


@dataclass(frozen=True)
class NormBracket:
    inner: object


@dataclass(frozen=True)
class QuantifiedNorm:
    kind: str
    var: str
    domain: object
    body: object


# landmark patterns


@dataclass(frozen=True)
class PRef:
    name: str


@dataclass(frozen=True)
class PBefore:
    items: tuple


@dataclass(frozen=True)
class POr:
    items: tuple


@dataclass(frozen=True)
class PAnd:
    items: tuple


# ---------------------------------------------------------------------------------------------- parser


class NormSyntaxError(ValueError):
    """A mistake in norm text, with its place: line and column within the text (1-based)."""

    def __init__(self, message: str, text: str, line: int, column: int, source: str | None = None):
        self.reason = message
        self.text = text
        self.line = line
        self.column = column
        self.source = source
        where = f"{source}:" if source else ""
        super().__init__(f"{where}{line}:{column}: {message}")


_TOKEN_WORDS = {
    "LPAR": "'('",
    "RPAR": "')'",
    "LSQB": "'['",
    "RSQB": "']'",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "COMMA": "','",
    "COLON": "':'",
    "NAME": "a name",
    "STRING": "a quoted string",
    "NUMBER": "a number",
    "DURATION": "a duration",
    "PARAM": "a $parameter",
    "COMP": "a comparison",
    "$END": "the end of the text",
    "BEFORE": "BEFORE",
    "AND": "AND",
    "OR": "OR",
    "NOT": "NOT",
    "THEN": "THEN",
    "IF": "IF",
    "DONE": "DONE",
    "IN": "in",
    "ELEMENT": "∈",
    "OBLIGED": "OBLIGED",
    "PERMITTED": "PERMITTED",
    "FORBIDDEN": "FORBIDDEN",
    "PROHIBITED": "PROHIBITED",
    "FORALL": "forall",
    "EXISTS": "exists",
    "U_FORALL": "∀",
    "U_EXISTS": "∃",
}


def _expected(names) -> str:
    words = sorted({_TOKEN_WORDS.get(n, n) for n in names})
    if len(words) > 8:
        words = [*words[:8], "…"]
    return ", ".join(words)


@v_args(inline=True)
class _ToTree(Transformer):
    # terms
    def name(self, tok):
        return Name(str(tok))

    def string(self, tok):
        return Str(str(tok)[1:-1])

    def number(self, tok):
        return Number(str(tok))

    def duration(self, tok):
        text = str(tok).replace(" ", "")
        for unit in ("min", "sec", "ms", "s"):
            if text.endswith(unit):
                return Duration(text[: -len(unit)], unit)
        raise ValueError(f"unknown unit in {text}")

    def param(self, tok):
        return Param(str(tok)[1:])

    def modality(self, tok):
        return str(tok)

    def quant(self, tok):
        return {"∀": "forall", "∃": "exists"}.get(str(tok), str(tok))

    def in_(self, tok):
        return "in"

    def pred(self, tok):
        return str(tok)

    # formulas
    def bound(self, op, value):
        return Bound(str(op), value)

    def atom(self, pred, *args):
        return Atom(pred, tuple(a for a in args if a is not None))

    def done(self, _kw, agent, form):
        return Done(agent, form)

    def negation(self, _kw, form):
        return Not(form)

    def comparison(self, left, op=None, right=None):
        return left if op is None else Compare(str(op), left, right)

    def conj(self, *parts):
        items = _operands(parts)
        return items[0] if len(items) == 1 else And(tuple(items))

    def disj(self, *parts):
        items = _operands(parts)
        return items[0] if len(items) == 1 else Or(tuple(items))

    def paren(self, inner):
        return inner

    def bracket(self, inner):
        return Bracket(inner)

    def set(self, *items):
        return SetOf(tuple(i for i in items if i is not None))

    def quantified(self, kind, var, _in, domain, body):
        return Quantified(kind, str(var), domain, body)

    # norms
    def deontic(self, modality, holder, form, _before=None, deadline=None):
        return Deontic(modality, holder, form, deadline)

    def conditional(self, _if, condition, _then, norm):
        return Conditional(condition, norm)

    def norm_and(self, *parts):
        items = _operands(parts)
        return items[0] if len(items) == 1 else NormAnd(tuple(items))

    def norm_paren(self, inner):
        return inner

    def norm_bracket(self, inner):
        return NormBracket(inner)

    def quantified_norm(self, kind, var, _in, domain, body):
        return QuantifiedNorm(kind, str(var), domain, body)

    # patterns
    def pat_ref(self, tok):
        return PRef(str(tok))

    def pat_before(self, *parts):
        items = [p for p in parts if not isinstance(p, Token)]
        return items[0] if len(items) == 1 else PBefore(tuple(items))

    def pat_or(self, *parts):
        items = _operands(parts)
        return items[0] if len(items) == 1 else POr(tuple(items))

    def pat_and(self, *parts):
        items = _operands(parts)
        return items[0] if len(items) == 1 else PAnd(tuple(items))


def _operands(parts) -> list:
    """The operands of a connective: A AND B AND C is one node of three; the keyword tokens drop out."""
    return [p for p in parts if not isinstance(p, Token)]


@lru_cache
def _parser() -> Lark:
    return Lark(
        GRAMMAR.read_text(encoding="utf-8"),
        parser="lalr",
        start=["norm", "formula", "pattern"],
        maybe_placeholders=True,
    )


def _parse(text: str, start: str, source: str | None):
    try:
        tree = _parser().parse(text, start=start)
        return _ToTree().transform(tree)
    except UnexpectedEOF as exc:
        line = text.count("\n") + 1
        column = len(text.rsplit("\n", 1)[-1]) + 1
        raise NormSyntaxError(
            f"the text ends too early; expected {_expected(exc.expected)}", text, line, column, source
        ) from None
    except UnexpectedToken as exc:
        if exc.token.type == "$END":
            line = text.count("\n") + 1
            column = len(text.rsplit("\n", 1)[-1]) + 1
            message = f"the text ends too early; expected {_expected(exc.expected)}"
        else:
            line, column = exc.line, exc.column
            message = f"unexpected {exc.token!s:.30}; expected {_expected(exc.expected)}"
        raise NormSyntaxError(message, text, line, column, source) from None
    except UnexpectedCharacters as exc:
        pos = exc.pos_in_stream or 0
        char = text[pos] if pos < len(text) else ""
        raise NormSyntaxError(f"unexpected character {char!r}", text, exc.line, exc.column, source) from None
    except UnexpectedInput as exc:  # pragma: no cover - other lark input errors
        raise NormSyntaxError(str(exc), text, getattr(exc, "line", 1), getattr(exc, "column", 1), source) from None
    except VisitError as exc:
        raise NormSyntaxError(str(exc.orig_exc), text, 1, 1, source) from None


def parse_norm(text: str, source: str | None = None):
    return _parse(text, "norm", source)


def parse_formula(text: str, source: str | None = None):
    return _parse(text, "formula", source)


def parse_pattern(text: str, source: str | None = None):
    return _parse(text, "pattern", source)


# ---------------------------------------------------------------------------------------------- printers

# Precedence of formula nodes, loosest first: a child printed where a tighter one is needed gets parentheses.
_PREC = {Quantified: 0, Or: 1, And: 2, Not: 3, Compare: 4}


def _prec(node) -> int:
    return _PREC.get(type(node), 5)


@dataclass
class _Style:
    """How one printer spells the notation."""

    modality: Callable[[Deontic, str, str, str | None], str]
    done: Callable[[str, str], str]
    not_: str
    and_: str
    or_: str
    implies: Callable[[str, str], str]
    quant: Callable[[str, str, str, str], str]
    before: str
    comp: dict[str, str] = field(default_factory=dict)
    html: bool = False
    params: dict[str, str] | None = None


def _text(s: str, style: _Style) -> str:
    return escape(s) if style.html else s


def _term(node, style: _Style) -> str:
    if isinstance(node, Name):
        return _text(node.text, style)
    if isinstance(node, Str):
        return _text(f"'{node.text}'", style)
    if isinstance(node, Number):
        return node.text
    if isinstance(node, Duration):
        return f"{node.amount}{node.unit}"
    if isinstance(node, Param):
        if style.params and node.name in style.params:
            return _text(style.params[node.name], style)
        return _text(f"${node.name}", style)
    raise TypeError(node)


def _formula(node, style: _Style, need: int = 0) -> str:
    text = _formula_bare(node, style)
    return f"({text})" if _prec(node) < need else text


def _formula_bare(node, style: _Style) -> str:
    f = _formula
    if isinstance(node, (Name, Str, Number, Duration, Param)):
        return _term(node, style)
    if isinstance(node, Bound):
        return f"{_text(style.comp.get(node.op, node.op), style)} {_term(node.value, style)}"
    if isinstance(node, Atom):
        return f"{_text(node.pred, style)}({', '.join(f(a, style) for a in node.args)})"
    if isinstance(node, Done):
        return style.done(_term_or_formula(node.agent, style), f(node.form, style))
    if isinstance(node, Not):
        return f"{style.not_}{f(node.form, style, 3)}"
    if isinstance(node, And):
        return f" {style.and_} ".join(f(i, style, 3) for i in node.items)
    if isinstance(node, Or):
        return f" {style.or_} ".join(f(i, style, 2) for i in node.items)
    if isinstance(node, Compare):
        op = _text(style.comp.get(node.op, node.op), style)
        return f"{f(node.left, style, 5)} {op} {f(node.right, style, 5)}"
    if isinstance(node, Bracket):
        return f"[{f(node.inner, style)}]"
    if isinstance(node, SetOf):
        return "{" + ", ".join(f(i, style) for i in node.items) + "}"
    if isinstance(node, Quantified):
        return style.quant(node.kind, _text(node.var, style), _term_or_formula(node.domain, style), f(node.body, style))
    raise TypeError(f"not a formula: {node!r}")


def _term_or_formula(node, style: _Style) -> str:
    return _formula(node, style)


def _norm(node, style: _Style, nested: bool = False) -> str:
    if isinstance(node, Deontic):
        form = _formula(node.form, style)
        deadline = _formula(node.deadline, style) if node.deadline is not None else None
        return style.modality(node, _term_or_formula(node.holder, style), form, deadline)
    if isinstance(node, Conditional):
        text = style.implies(_formula(node.condition, style), _norm(node.norm, style))
        return f"({text})" if nested else text
    if isinstance(node, QuantifiedNorm):
        text = style.quant(
            node.kind, _text(node.var, style), _term_or_formula(node.domain, style), _norm(node.body, style)
        )
        return f"({text})" if nested else text
    if isinstance(node, NormAnd):
        text = f" {style.and_} ".join(_norm(i, style, nested=True) for i in node.items)
        return f"({text})" if nested else text
    if isinstance(node, NormBracket):
        return f"[{_norm(node.inner, style)}]"
    return _formula(node, style)


def _pattern(node, style: _Style, need: int = 0) -> str:
    prec = {PBefore: 0, POr: 1, PAnd: 2}.get(type(node), 3)
    if isinstance(node, PRef):
        text = _text(node.name, style)
    elif isinstance(node, PBefore):
        text = f" {style.before} ".join(_pattern(i, style, 1) for i in node.items)
    elif isinstance(node, POr):
        text = f" {style.or_} ".join(_pattern(i, style, 2) for i in node.items)
    elif isinstance(node, PAnd):
        text = f" {style.and_} ".join(_pattern(i, style, 3) for i in node.items)
    else:
        raise TypeError(node)
    return f"({text})" if prec < need else text


def _print(node, style: _Style) -> str:
    if isinstance(node, (PRef, PBefore, POr, PAnd)):
        return _pattern(node, style)
    return _norm(node, style)


def _semi_modality(node: Deontic, holder: str, form: str, deadline: str | None) -> str:
    tail = f" BEFORE {deadline}" if deadline is not None else ""
    return f"{node.modality}({holder}, {form}{tail})"


SEMIFORMAL = _Style(
    modality=_semi_modality,
    done=lambda agent, form: f"DONE({agent}, {form})",
    not_="NOT ",
    and_="AND",
    or_="OR",
    implies=lambda cond, norm: f"IF {cond} THEN {norm}",
    quant=lambda kind, var, dom, body: f"{kind} {var} in {dom}: {body}",
    before="BEFORE",
)


def _formal_style(html: bool, params: dict[str, str] | None) -> _Style:
    def sub(letter: str, who: str) -> str:
        return f"{letter}<sub>{who}</sub>" if html else f"{letter}_{who}"

    def modality(node: Deontic, holder: str, form: str, deadline: str | None) -> str:
        body = f"{form} ≤ {deadline}" if deadline is not None else form
        return f"{sub(node.kind, holder)}({body})"

    return _Style(
        modality=modality,
        done=lambda agent, form: f"{sub('D', agent)} {form}",
        not_="¬",
        and_="∧",
        or_="∨",
        implies=lambda cond, norm: f"{cond} → {norm}",
        quant=lambda kind, var, dom, body: f"{'∀' if kind == 'forall' else '∃'}{var} ∈ {dom}: {body}",
        before="≤",
        comp={"<=": "≤", ">=": "≥", "!=": "≠"},
        html=html,
        params=params,
    )


def semiformal(node, params: dict[str, str] | None = None) -> str:
    """The thesis's semi-formal notation; with `params`, $names print as their values (for reading)."""
    if params is None:
        return _print(node, SEMIFORMAL)
    style = _Style(**{**SEMIFORMAL.__dict__, "params": params})
    return _print(node, style)


def formal(node, html: bool = False, params: dict[str, str] | None = None) -> str:
    """The LCR notation: O_a, F_a, P_a for the modalities, D_a for DONE, ≤ for BEFORE, ¬ ∧ ∨ → ∀ ∃."""
    return _print(node, _formal_style(html, params))


# ---------------------------------------------------------------------------------------------- walking


def walk(node) -> Iterator[object]:
    """Every node of a tree, depth first."""
    yield node
    for child in children(node):
        yield from walk(child)


def children(node) -> tuple:
    if isinstance(node, (Atom,)):
        return node.args
    if isinstance(node, (And, Or, SetOf, NormAnd, PBefore, POr, PAnd)):
        return node.items
    if isinstance(node, Done):
        return (node.agent, node.form)
    if isinstance(node, (Not,)):
        return (node.form,)
    if isinstance(node, (Bracket, NormBracket)):
        return (node.inner,)
    if isinstance(node, Compare):
        return (node.left, node.right)
    if isinstance(node, Bound):
        return (node.value,)
    if isinstance(node, (Quantified, QuantifiedNorm)):
        return (node.domain, node.body)
    if isinstance(node, Deontic):
        return (node.holder, node.form) + ((node.deadline,) if node.deadline is not None else ())
    if isinstance(node, Conditional):
        return (node.condition, node.norm)
    return ()


def params_used(node) -> set[str]:
    return {n.name for n in walk(node) if isinstance(n, Param)}


def deontics(node) -> Iterator[tuple[Deontic, tuple, tuple]]:
    """Each deontic expression of a norm with its conditions and the quantifiers around it."""

    def go(n, conditions: tuple, quantifiers: tuple):
        if isinstance(n, Deontic):
            yield n, conditions, quantifiers
        elif isinstance(n, Conditional):
            yield from go(n.norm, (*conditions, n.condition), quantifiers)
        elif isinstance(n, QuantifiedNorm):
            yield from go(n.body, conditions, (*quantifiers, (n.kind, n.var, n.domain)))
        elif isinstance(n, NormAnd):
            for item in n.items:
                yield from go(item, conditions, quantifiers)
        elif isinstance(n, NormBracket):
            yield from go(n.inner, conditions, quantifiers)

    yield from go(node, (), ())


def substitute(node, mapping):
    """The tree with names replaced by `mapping` (name -> text), inside predicates' arguments too."""
    if not mapping:
        return node
    if isinstance(node, Name) and node.text in mapping:
        return Name(mapping[node.text])
    if isinstance(node, Atom):
        return Atom(node.pred, tuple(substitute(a, mapping) for a in node.args))
    return node


def strip_brackets(node):
    while isinstance(node, (Bracket, NormBracket)):
        node = node.inner
    return node


def landmark_refs(pattern) -> list[str]:
    return [n.name for n in walk(pattern) if isinstance(n, PRef)]
