"""Capture-study throughput: runs per core-hour, 1 → 2 workers, scheduler overhead.

    python bench/study.py [--runs N] [--orbits 20] [--repeat K]

Runs the shipped study (studies/capture-case1.toml: Case-1-like tumbling at its study tolerance)
cut to N runs, on a fresh LocalCluster of 1 and then 2 worker processes, K times each, and prints
the medians of:

- wall: the study's wall time with the cluster start excluded (summary.json's ``wall_s``);
- runs per core-hour: runs / (workers × wall) — target ≥ 10,000;
- scheduler overhead: 1 − (time inside the runs) / (workers × wall) — target < 2 %;
- the speed-up from 1 to 2 workers — target ≥ 1.8×.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import tomllib
from pathlib import Path

import lzeebe.study

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import machine_line  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "studies" / "capture-case1.toml"


def study(runs: int, orbits: float) -> dict:
    """The shipped study as a mapping, cut to ``runs`` runs of ``orbits`` orbits."""
    data = tomllib.loads(STUDY.read_text(encoding="utf-8"))
    data["scenario"] = str((STUDY.parent / data["scenario"]).resolve())
    data["runs"] = runs
    data["set"] = {**data["set"], "run.orbits": orbits}
    return data


def one(runs: int, orbits: float, workers: int) -> dict:
    """One study on a fresh LocalCluster; its summary.json."""
    with tempfile.TemporaryDirectory() as tmp:
        lzeebe.study.run(study(runs, orbits), out=tmp, workers=workers)
        return json.loads((Path(tmp) / "summary.json").read_text())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=80)
    ap.add_argument("--orbits", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    print(machine_line())
    print(
        f"study: {STUDY.name} cut to {args.runs} runs of {args.orbits:g} orbits; medians of "
        f"{args.repeat}"
    )
    rows = {}
    for workers in (1, 2):
        got = [one(args.runs, args.orbits, workers) for _ in range(args.repeat)]
        rows[workers] = {
            "wall_s": statistics.median(s["wall_s"] for s in got),
            "runs_per_core_hour": statistics.median(s["runs_per_core_hour"] for s in got),
            "overhead": statistics.median(s["scheduler_overhead"] for s in got),
            "cluster_start_s": statistics.median(s["cluster_start_s"] for s in got),
            "batch": got[0]["batch_size"],
        }
    print(
        f"{'workers':>8} {'wall s':>8} {'runs/core-h':>12} {'overhead':>9} "
        f"{'cluster start s':>16} {'batch':>6}"
    )
    for w, r in rows.items():
        print(
            f"{w:>8} {r['wall_s']:8.2f} {r['runs_per_core_hour']:12,.0f} "
            f"{100 * r['overhead']:8.1f}% {r['cluster_start_s']:16.2f} {r['batch']:>6}"
        )
    speedup = rows[1]["wall_s"] / rows[2]["wall_s"]
    rate = rows[2]["runs_per_core_hour"]
    print(
        f"runs per core-hour (2 workers): {rate:,.0f}  (target ≥ 10,000: "
        f"{'met' if rate >= 10_000 else 'not met'})"
    )
    print(
        f"1 → 2 workers: {speedup:.2f}×  (target ≥ 1.8×: {'met' if speedup >= 1.8 else 'not met'})"
    )
    over = max(r["overhead"] for r in rows.values())
    print(
        f"scheduler overhead: up to {100 * over:.1f} %  (target < 2 %: "
        f"{'met' if over < 0.02 else 'not met'})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
