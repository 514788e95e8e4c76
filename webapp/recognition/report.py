"""The evaluation report as a page with plots (one self-contained HTML file) and as a short text summary."""

from __future__ import annotations

from collections.abc import Sequence

from jinja2 import Environment, FileSystemLoader, select_autoescape

from webapp import PROJECT_ROOT
from webapp.recognition import plots

MODEL_NAMES = {
    "touchline": "Touchline (the model chosen on the training windows)",
    "markov_chain": "Markov chain (Touchline)",
    "markov_chain_thesis": "Markov chain (thesis: 4-d actions, 4 × 2 cells)",
    "naive_floor": "naive floor",
    "goal_distance": "goal-distance threshold",
    "gaussian_hmm": "Gaussian HMM (hmmlearn)",
    "logistic_regression": "logistic regression (scikit-learn)",
}
WHAT_IS_SEEN = {
    "recognise": "share of the 10-s window seen (from its start)",
    "anticipate": "share of the 5 s before the window seen (the newest part)",
    "role": "share of the role window seen (from its start)",
}


def charts(report: dict) -> dict:
    """The plots of a report, as SVG text, per split."""
    classes = report["classes"]
    out = {}
    for split_name, split in report["splits"].items():
        models = split["models"]
        c = {}
        for measure in ("precision", "recall", "f1"):
            marks = report.get("thesis") if measure == "precision" else None
            c[measure] = plots.bars(
                f"{measure} per class ({split_name})",
                classes,
                {MODEL_NAMES.get(m, m): [v["classes"][k][measure] for k in classes] for m, v in models.items()},
                marks=marks,
            )
        c["macro_f1"] = plots.bars(
            f"macro-F1 and undecided share ({split_name})",
            ["macro-F1", "undecided"],
            {MODEL_NAMES.get(m, m): [v["macro_f1"], v["undecided"]] for m, v in models.items()},
        )
        c["margins"] = plots.histogram(
            f"the chain's margin between its two best answers ({split_name})",
            split["margins"],
            mark=split.get("undecided_below"),
            mark_label="below this: undecided",
        )
        if split.get("calibration") and split["calibration"]["bins"]:
            bins = split["calibration"]["bins"]
            centres = [(b["low"] + b["high"]) / 2 for b in bins]
            c["calibration"] = plots.lines(
                f"Touchline's confidence against how often it is right ({split_name}; ECE "
                f"{split['calibration']['ece']:.3f})",
                centres,
                {"share of answers right": [b["right"] for b in bins], "perfect calibration": centres},
                x_label="confidence bin (the belief in the likeliest behaviour, shown beside the answer)",
            )
        if split.get("seen_curve"):
            curve = split["seen_curve"]
            xs = [row["share"] for row in curve]
            series: dict[str, Sequence[float]] = {}
            for name in ("markov_chain", "naive_floor"):
                for k in classes:
                    series[f"{MODEL_NAMES[name]}: {k}"] = [row[name]["precision"][k] for row in curve]
            c["seen"] = plots.lines(
                f"precision against how much was seen ({split_name})", xs, series, x_label=WHAT_IS_SEEN[report["task"]]
            )
        out[split_name] = c
    return out


def band_name(band: dict, short: bool = False) -> str:
    """A band of `evaluate.by_movement` as the report names it (`short`: its range alone, as the page's table)."""
    high = f"to {band['high']:.0f} mm" if band["high"] is not None else "or more"
    return f"{band['low']:.0f} mm {high}" if short else f"moved {band['low']:.0f} mm {high} in the view"


def band_summary(band: dict, classes: Sequence[str]) -> str:
    """What the models answered in one band of `evaluate.by_movement`, in a line."""
    parts = [f"{band['windows']} windows ({band['share']:.1%})"]
    for name, m in band["models"].items():
        said = ", ".join(f"{c} {m[c]['right']} right of {m[c]['said']}" for c in classes)
        parts.append(f"{name} {said}, {m['undecided']} undecided")
    parts.append(f"touchline's confidence {band['confidence']:.3f} against {band['right']:.3f} right")
    return "; ".join(parts)


def render(report: dict) -> str:
    env = Environment(loader=FileSystemLoader(str(PROJECT_ROOT / "templates")), autoescape=select_autoescape())
    return env.get_template("recognition/evaluation.html").render(
        report=report, charts=charts(report), names=MODEL_NAMES, band_name=band_name
    )


def summary(report: dict) -> str:
    lines = [
        f"task {report['task']}: {report['windows']} windows of {report['players']} players; labels {report['labels']}"
    ]
    for split_name, split in report["splits"].items():
        for name, m in split["models"].items():
            per = "; ".join(f"{k} P {v['precision']:.3f} R {v['recall']:.3f}" for k, v in m["classes"].items())
            lines.append(
                f"{split_name:18} {name:20} {per}; macro-F1 {m['macro_f1']:.3f}; undecided {m['undecided']:.1%}"
            )
    for split_name, split in report["splits"].items():
        for chosen in split.get("chosen") if isinstance(split.get("chosen"), list) else [split.get("chosen")]:
            if chosen:
                lines.append(f"{split_name:18} chose {chosen['why']}")
    for split_name, split in report["splits"].items():
        for band in split.get("by_movement", []):
            lines.append(f"{split_name:18} {band_name(band)}: " + band_summary(band, report["classes"]))
    lines.append("goals:")
    for g in report["goals"]:
        lines.append(
            f"  {'met ' if g['met'] else 'MISSED'} {g['what']} ({g['split']}): {g['value']:.3f} "
            f"(target {g['target']:.3f})"
        )
    return "\n".join(lines)
