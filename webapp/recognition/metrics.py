"""Scores of a model's answers: precision, recall and F1 per class, macro-F1, the undecided share, the confusion
table; and how well its confidence says how often it is right (calibration, ECE)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from webapp.recognition.labels import OPP, OWN
from webapp.recognition.model import UNDECIDED


def calibration(truth: Sequence[str], likeliest: Sequence[str], confidence: Sequence[float], bins: int = 10) -> dict:
    """How well the product's confidence says how often it is right: per confidence bin, the share of windows whose
    likeliest behaviour was the true one, and the expected calibration error (the bins' gaps weighted by size). The
    confidence is the belief in the likeliest behaviour, shown beside an undecided answer too, so it is judged by
    the likeliest behaviour, decided or not."""
    right = np.array([t == a for t, a in zip(truth, likeliest, strict=True)], dtype=float)
    conf = np.asarray(confidence, dtype=float)
    rows, ece = [], 0.0
    for i in range(bins):
        lo, hi = i / bins, (i + 1) / bins
        inside = (conf >= lo) & ((conf < hi) | (i == bins - 1))
        if inside.any():
            rows.append(
                {
                    "low": lo,
                    "high": hi,
                    "n": int(inside.sum()),
                    "confidence": float(conf[inside].mean()),
                    "right": float(right[inside].mean()),
                }
            )
            ece += inside.mean() * abs(conf[inside].mean() - right[inside].mean())
    return {
        "bins": rows,
        "ece": float(ece),
        "mean_confidence": float(conf.mean()) if len(conf) else 0.0,
        "right": float(right.mean()) if len(right) else 0.0,
    }


def metrics(truth: Sequence[str], predicted: Sequence[str], classes: Sequence[str] = (OWN, OPP)) -> dict:
    per = {}
    for c in classes:
        tp = sum(t == c and p == c for t, p in zip(truth, predicted, strict=False))
        fp = sum(t != c and p == c for t, p in zip(truth, predicted, strict=False))
        fn = sum(t == c and p != c for t, p in zip(truth, predicted, strict=False))
        precision = tp / (tp + fp) if tp + fp else 0.0
        recall = tp / (tp + fn) if tp + fn else 0.0
        f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
        per[c] = {"precision": precision, "recall": recall, "f1": f1, "support": sum(t == c for t in truth)}
    columns = [*classes, UNDECIDED]
    counts = Counter(zip(truth, predicted, strict=False))
    return {
        "classes": per,
        "macro_f1": float(np.mean([per[c]["f1"] for c in classes])),
        "undecided": sum(p == UNDECIDED for p in predicted) / max(1, len(predicted)),
        "confusion": {
            "rows": list(classes),
            "columns": columns,
            "counts": [[counts[(t, p)] for p in columns] for t in classes],
        },
        "n": len(truth),
    }
