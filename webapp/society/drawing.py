"""Small SVG drawings for the organisation browser: the role dependency graph and landmark patterns."""

from __future__ import annotations

import math
from html import escape

from webapp.society import patterns

TYPE_COLOURS = {"network": "#1f7a3f", "hierarchy": "#1d4f91", "market": "#b25b00", None: "#8a8f98"}


def _arrow_marker(ident: str, colour: str) -> str:
    return (
        f'<marker id="{ident}" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
        'orient="auto-start-reverse">'
        f'<path d="M 0 0 L 10 5 L 0 10 z" fill="{colour}"/></marker>'
    )


def dependency_graph(roles: list[str], edges: list[dict], width: int = 760, height: int = 620) -> str:
    """Roles on a circle; an arrow per dependency (source depends on target), coloured by its RSCT type."""
    cx, cy, radius = width / 2, height / 2 + 10, min(width, height) / 2 - 90
    pos = {
        r: (
            cx + radius * math.cos(2 * math.pi * i / len(roles) - math.pi / 2),
            cy + radius * math.sin(2 * math.pi * i / len(roles) - math.pi / 2),
        )
        for i, r in enumerate(roles)
    }
    merged: dict[tuple[str, str], dict] = {}
    for e in edges:
        key = (e["from"], e["to"])
        entry = merged.setdefault(key, {"objectives": [], "type": e["type"], "in_figure": e["in_figure"]})
        if e["objective"] not in entry["objectives"]:
            entry["objectives"].append(e["objective"])
        entry["in_figure"] = entry["in_figure"] or e["in_figure"]
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" class="graph" role="img" '
        'aria-label="Role dependency graph">',
        "<defs>" + "".join(_arrow_marker(f"arrow-{t or 'none'}", c) for t, c in TYPE_COLOURS.items()) + "</defs>",
    ]
    for (a, b), e in sorted(merged.items()):
        (x1, y1), (x2, y2) = pos[a], pos[b]
        bend = 0.18 if (b, a) in merged else 0.0
        mx, my = (x1 + x2) / 2 + bend * (y2 - y1), (y1 + y2) / 2 - bend * (x2 - x1)
        dx, dy = x2 - mx, y2 - my
        d = math.hypot(dx, dy) or 1
        ex, ey = x2 - 42 * dx / d, y2 - 42 * dy / d
        sx, sy = (
            x1 + 42 * (mx - x1) / (math.hypot(mx - x1, my - y1) or 1),
            y1 + 42 * (my - y1) / (math.hypot(mx - x1, my - y1) or 1),
        )
        colour = TYPE_COLOURS.get(e["type"], TYPE_COLOURS[None])
        dash = "" if e["in_figure"] else ' stroke-dasharray="5 4"'
        label = escape(", ".join(e["objectives"]))
        out.append(
            f'<g class="edge" data-from="{escape(a)}" data-to="{escape(b)}" data-type="{e["type"] or "none"}">'
            f"<title>{escape(a)} depends on {escape(b)}: {label} ({e['type'] or 'no RSCT type'})</title>"
            f'<path d="M {sx:.1f} {sy:.1f} Q {mx:.1f} {my:.1f} {ex:.1f} {ey:.1f}" fill="none" '
            f'stroke="{colour}" stroke-width="1.6"{dash} marker-end="url(#arrow-{e["type"] or "none"})"/></g>'
        )
    for r, (x, y) in pos.items():
        out.append(
            f'<g class="node" data-role="{escape(r)}"><circle cx="{x:.1f}" cy="{y:.1f}" r="36" fill="#ffffff" '
            'stroke="#1d2420" stroke-width="1.5"/>'
            f'<text x="{x:.1f}" y="{y + 4:.1f}" font-size="13" text-anchor="middle" '
            f'font-weight="600">{escape(r)}</text></g>'
        )
    legend_y = 18
    for i, (t, c) in enumerate((k, v) for k, v in TYPE_COLOURS.items()):
        out.append(
            f'<g class="legend"><line x1="{12 + i * 130}" y1="{legend_y}" x2="{40 + i * 130}" y2="{legend_y}" '
            f'stroke="{c}" stroke-width="2"/>'
            f'<text x="{46 + i * 130}" y="{legend_y + 4}" font-size="11">{t or "no RSCT type"}</text></g>'
        )
    out.append(
        f'<text x="12" y="{legend_y + 20}" font-size="11" fill="#5f6b64">dashed: left out of Figure 3.2 · '
        "hover an arrow for its objectives; the table lists them</text>"
    )
    out.append("</svg>")
    return "".join(out)


def pattern_graph(pattern, landmarks: list) -> str:
    """A landmark pattern left to right: λS, the landmarks in their partial order, λE; OR branches dashed."""
    names = [mark.id for mark in landmarks]
    labels = {mark.id: mark.label for mark in landmarks}
    edges = set(patterns.order_edges(pattern))
    starts, ends = patterns.entries(pattern), patterns.exits(pattern)
    edges |= {("λS", s) for s in starts} | {(e, "λE") for e in ends}
    layer = patterns.layers(["λS", *names, "λE"], edges)
    layer["λE"] = max(layer.values()) + (0 if layer["λE"] > max(layer[n] for n in names or ["λS"]) else 1)
    columns: dict[int, list[str]] = {}
    for n in ["λS", *names, "λE"]:
        columns.setdefault(layer[n], []).append(n)
    in_or = {n for branch in patterns.or_branches(pattern) for part in branch for n in part}
    col_w, row_h, box_w, box_h = 150, 64, 108, 38
    width = col_w * (max(columns) + 1) + 20
    height = row_h * max(len(c) for c in columns.values()) + 30
    pos = {}
    for c, members in columns.items():
        top = (height - row_h * len(members)) / 2
        for i, n in enumerate(members):
            pos[n] = (20 + c * col_w, top + i * row_h + (row_h - box_h) / 2)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" class="pattern" role="img" '
        'aria-label="Landmark pattern">',
        "<defs>" + _arrow_marker("parrow", "#1d2420") + "</defs>",
    ]
    for a, b in sorted(edges):
        (x1, y1), (x2, y2) = pos[a], pos[b]
        dash = ' stroke-dasharray="5 4"' if (a in in_or or b in in_or) and "λ" not in (a[:1] + b[:1]) else ""
        out.append(
            f'<line x1="{x1 + box_w:.0f}" y1="{y1 + box_h / 2:.0f}" x2="{x2 - 2:.0f}" '
            f'y2="{y2 + box_h / 2:.0f}" stroke="#1d2420" stroke-width="1.3"{dash} marker-end="url(#parrow)"/>'
        )
    for n, (x, y) in pos.items():
        text = labels.get(n, n)
        fill = "#e3f1e7" if n in ("λS", "λE") else "#ffffff"
        out.append(
            f'<g class="landmark" data-landmark="{escape(n)}"><rect x="{x:.0f}" y="{y:.0f}" width="{box_w}" '
            f'height="{box_h}" rx="6" fill="{fill}" stroke="#1d2420"/>'
            f'<text x="{x + box_w / 2:.0f}" y="{y + box_h / 2 + 4:.0f}" font-size="12" '
            f'text-anchor="middle">{escape(text)}</text></g>'
        )
    out.append("</svg>")
    return "".join(out)
