"""Where every benchmark writes its figures: bench/results/<name>.json (or $TOUCHLINE_BENCH_RESULTS/<name>.json)."""

import json
import os
from pathlib import Path

# the suite runs every benchmark at a small size and points this elsewhere, so a full run's figures stay
RESULTS = Path(os.environ.get("TOUCHLINE_BENCH_RESULTS") or Path(__file__).resolve().parent / "results")


def write_result(name: str, result: dict) -> Path:
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.json"
    path.write_text(json.dumps(result, indent=2))
    return path
