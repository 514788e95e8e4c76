"""Small SVG charts for the evaluation page: grouped bars, a histogram and lines. Plain SVG text, so the page is
one self-contained file that opens anywhere (no script, no network)."""

from __future__ import annotations

from collections.abc import Sequence
from html import escape

import numpy as np

COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")
W, H, PAD_L, PAD_B, PAD_T = 640, 260, 44, 54, 24


def _frame(title: str, ymax: float, ticks: int = 5, fmt: str = "{:.1f}") -> list[str]:
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" role="img" '
        f'aria-label="{escape(title)}" class="chart">',
        f'<text x="{PAD_L}" y="16" font-size="13" font-weight="bold">{escape(title)}</text>',
    ]
    for i in range(ticks + 1):
        v = ymax * i / ticks
        y = _y(v, ymax)
        out.append(
            f'<line x1="{PAD_L}" x2="{W - 8}" y1="{y:.1f}" y2="{y:.1f}" stroke="#ddd"/>'
            f'<text x="{PAD_L - 4}" y="{y + 4:.1f}" font-size="10" text-anchor="end">{fmt.format(v)}</text>'
        )
    return out


def _y(v: float, ymax: float) -> float:
    return H - PAD_B - (H - PAD_B - PAD_T) * (v / ymax if ymax else 0)


def _legend(out: list[str], names: Sequence[str]) -> None:
    """The legend under the chart, wrapped onto as many rows as it needs (the chart grows to hold them)."""
    x, row = float(PAD_L), 0
    for i, name in enumerate(names):
        width = 18 + 5.6 * len(name)
        if x + width > W and x > PAD_L:
            x, row = PAD_L, row + 1
        y = H - 16 + 14 * row
        out.append(
            f'<rect x="{x:.0f}" y="{y}" width="10" height="10" fill="{COLOURS[i % len(COLOURS)]}"/>'
            f'<text x="{x + 14:.0f}" y="{y + 9}" font-size="10">{escape(name)}</text>'
        )
        x += width
    out[0] = out[0].replace(f'viewBox="0 0 {W} {H}"', f'viewBox="0 0 {W} {H + 14 * row}"')


def bars(
    title: str,
    groups: Sequence[str],
    series: dict[str, Sequence[float]],
    ymax: float = 1.0,
    marks: dict[str, float] | None = None,
) -> str:
    """Grouped bars: one group per label on the x axis, one bar per series; marks draw a dashed reference line
    over the group of that name (a published result)."""
    out = _frame(title, ymax)
    inner = W - 8 - PAD_L
    gw = inner / max(1, len(groups))
    bw = gw * 0.8 / max(1, len(series))
    for g, group in enumerate(groups):
        x0 = PAD_L + g * gw + gw * 0.1
        for s, (name, values) in enumerate(series.items()):
            v = float(values[g])
            y = _y(min(v, ymax), ymax)
            out.append(
                f'<rect x="{x0 + s * bw:.1f}" y="{y:.1f}" width="{bw * 0.92:.1f}" height="{H - PAD_B - y:.1f}" '
                f'fill="{COLOURS[s % len(COLOURS)]}"><title>{escape(name)}, {escape(group)}: {v:.3f}</title></rect>'
            )
        out.append(
            f'<text x="{x0 + gw * 0.4:.1f}" y="{H - PAD_B + 14}" font-size="11" '
            f'text-anchor="middle">{escape(group)}</text>'
        )
        if marks and group in marks:
            y = _y(marks[group], ymax)
            out.append(
                f'<line x1="{x0:.1f}" x2="{x0 + gw * 0.8:.1f}" y1="{y:.1f}" y2="{y:.1f}" stroke="#000" '
                'stroke-dasharray="4 3">'
                f"<title>published: {marks[group]:.3f}</title></line>"
            )
    _legend(out, list(series))
    out.append("</svg>")
    return "".join(out)


def histogram(
    title: str, values: Sequence[float], bins: int = 30, mark: float | None = None, mark_label: str = ""
) -> str:
    """Counts of values in equal bins; mark draws a vertical line (a threshold)."""
    v = np.asarray([x for x in values if np.isfinite(x)], dtype=float)
    if not len(v):
        return f'<p class="meta">{escape(title)}: no values.</p>'
    hi = float(np.quantile(v, 0.98)) if len(v) > 10 else float(v.max())
    lo = min(0.0, float(v.min()))
    counts, edges = np.histogram(np.clip(v, lo, hi), bins=bins, range=(lo, hi if hi > lo else lo + 1))
    ymax = float(max(1, counts.max()))
    out = _frame(title, ymax, fmt="{:.0f}")
    inner = W - 8 - PAD_L
    bw = inner / bins
    for i, c in enumerate(counts):
        y = _y(float(c), ymax)
        out.append(
            f'<rect x="{PAD_L + i * bw:.1f}" y="{y:.1f}" width="{bw * 0.95:.1f}" height="{H - PAD_B - y:.1f}" '
            f'fill="{COLOURS[0]}">'
            f"<title>{edges[i]:.1f} to {edges[i + 1]:.1f}: {int(c)}</title></rect>"
        )
    for frac in (0, 0.25, 0.5, 0.75, 1):
        x = PAD_L + frac * inner
        out.append(
            f'<text x="{x:.1f}" y="{H - PAD_B + 14}" font-size="10" '
            f'text-anchor="middle">{lo + frac * (edges[-1] - lo):.0f}</text>'
        )
    if mark is not None and lo <= mark <= edges[-1]:
        x = PAD_L + (mark - lo) / (edges[-1] - lo) * inner
        out.append(
            f'<line x1="{x:.1f}" x2="{x:.1f}" y1="{PAD_T}" y2="{H - PAD_B}" stroke="#d62728" stroke-width="2">'
            f"<title>{escape(mark_label)}</title></line>"
        )
    out.append(
        f'<text x="{W - 8}" y="{H - 22}" font-size="10" text-anchor="end">log-likelihood margin (values above '
        "the 98th percentile in the last bin)</text>"
    )
    out.append("</svg>")
    return "".join(out)


def lines(
    title: str, xs: Sequence[float], series: dict[str, Sequence[float]], ymax: float = 1.0, x_label: str = ""
) -> str:
    """One polyline per series over shared x values (0..1)."""
    out = _frame(title, ymax)
    inner = W - 8 - PAD_L
    x_lo, x_hi = 0.0, max(1.0, max(xs) if xs else 1.0)

    def px(x: float) -> float:
        return PAD_L + (x - x_lo) / (x_hi - x_lo) * inner

    for s, (name, values) in enumerate(series.items()):
        pts = " ".join(f"{px(x):.1f},{_y(min(float(v), ymax), ymax):.1f}" for x, v in zip(xs, values, strict=False))
        colour = COLOURS[s % len(COLOURS)]
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for x, v in zip(xs, values, strict=False):
            out.append(
                f'<circle cx="{px(x):.1f}" cy="{_y(min(float(v), ymax), ymax):.1f}" r="3" fill="{colour}">'
                f"<title>{escape(name)} at {x:.0%}: {float(v):.3f}</title></circle>"
            )
    for x in xs:
        out.append(f'<text x="{px(x):.1f}" y="{H - PAD_B + 14}" font-size="10" text-anchor="middle">{x:.0%}</text>')
    out.append(f'<text x="{W - 8}" y="{H - PAD_B + 28}" font-size="10" text-anchor="end">{escape(x_label)}</text>')
    _legend(out, list(series))
    out.append("</svg>")
    return "".join(out)
