"""Landmark patterns as partial orders: which landmarks come first, which come after which, and when the
pattern as a whole is complete (an OR is complete by either branch, an AND by all, BEFORE by its last part)."""

from __future__ import annotations

from collections.abc import Iterable

from webapp.society.language import PAnd, PBefore, POr, PRef


def entries(node) -> set[str]:
    """The landmarks that can come first in a part of a pattern."""
    if isinstance(node, PRef):
        return {node.name}
    if isinstance(node, PBefore):
        return entries(node.items[0])
    return set().union(*(entries(i) for i in node.items))


def exits(node) -> set[str]:
    """The landmarks that can come last in a part of a pattern."""
    if isinstance(node, PRef):
        return {node.name}
    if isinstance(node, PBefore):
        return exits(node.items[-1])
    return set().union(*(exits(i) for i in node.items))


def order_edges(node) -> set[tuple[str, str]]:
    """(a, b): a must be reached before b (the Hasse diagram of BEFORE)."""
    edges: set[tuple[str, str]] = set()
    if isinstance(node, PRef):
        return edges
    for item in node.items:
        edges |= order_edges(item)
    if isinstance(node, PBefore):
        for left, right in zip(node.items, node.items[1:], strict=False):
            edges |= {(a, b) for a in exits(left) for b in entries(right)}
    return edges


def requirement(node, target: str):
    """What must hold before `target` can be reached in order: a pattern part (or None if nothing)."""
    if isinstance(node, PRef):
        return None
    if isinstance(node, PBefore):
        for i, item in enumerate(node.items):
            if target in _names(item):
                inner = requirement(item, target)
                before = node.items[i - 1] if i > 0 else None
                if before is None:
                    return inner
                return before if inner is None else PAnd((before, inner))
        return None
    for item in node.items:
        if target in _names(item):
            return requirement(item, target)
    return None


def complete(node, reached: set[str]) -> bool:
    """Whether the landmarks reached complete this part of the pattern."""
    if isinstance(node, PRef):
        return node.name in reached
    if isinstance(node, POr):
        return any(complete(i, reached) for i in node.items)
    return all(complete(i, reached) for i in node.items)


def _names(node) -> set[str]:
    if isinstance(node, PRef):
        return {node.name}
    return set().union(*(_names(i) for i in node.items))


def alternatives(node) -> list[set[str]]:
    """The sets of landmarks that each complete the pattern (one per way through its ORs)."""
    if isinstance(node, PRef):
        return [{node.name}]
    if isinstance(node, POr):
        return [alt for i in node.items for alt in alternatives(i)]
    combos: list[set[str]] = [set()]
    for item in node.items:
        combos = [c | alt for c in combos for alt in alternatives(item)]
    return combos


def or_branches(node) -> list[list[set[str]]]:
    """Each OR in the pattern, with the landmarks of each of its branches."""
    found: list[list[set[str]]] = []
    if isinstance(node, POr):
        found.append([_names(i) for i in node.items])
    if not isinstance(node, PRef):
        for item in node.items:
            found += or_branches(item)
    return found


def layers(names: Iterable[str], edges: set[tuple[str, str]]) -> dict[str, int]:
    """Longest-path layering of a DAG, for drawing it left to right."""
    names = list(names)
    layer = dict.fromkeys(names, 0)
    for _ in range(len(names)):
        changed = False
        for a, b in edges:
            if layer.get(b, 0) < layer.get(a, 0) + 1:
                layer[b] = layer.get(a, 0) + 1
                changed = True
        if not changed:
            break
    return layer
