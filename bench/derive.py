"""Time the derivation from nothing, each item in a fresh Python process (no warm SymPy caches).

    .venv/bin/python bench/derive.py [--repeat 3] [--items derive3 derive4 write3 write4 all]

derive<n>: ``derive(ModelDescription(n))`` (SymPy only);
write<n>:  ``generate.write_model`` into a temporary folder — derive, CasADi functions, C source,
           manifest and audit: what ``lzeebe derive`` does per model;
all:       ``generate.write_all`` into a temporary folder — the whole ``lzeebe derive``.
"call" is the time of that call alone; "process" the child's wall time (interpreter start and
imports included). Items run interleaved, repeat by repeat. Benchmarks print figures; never tests.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time

from _common import machine_line

# The only use of lzeebe here: the child process below imports the derivation (public names).
CHILD = r"""
import json, sys, time
from pathlib import Path
t0 = time.perf_counter()
from lzeebe.derivation import generate
from lzeebe.derivation.derive import derive
from lzeebe.derivation.model import ModelDescription
item, out = sys.argv[1], Path(sys.argv[2])
t1 = time.perf_counter()
if item.startswith("derive"):
    derive(ModelDescription(int(item[6:])))
elif item.startswith("write"):
    generate.write_model(out, ModelDescription(int(item[5:])))
else:
    generate.write_all(out)
print(json.dumps({"import": t1 - t0, "call": time.perf_counter() - t1}))
"""

ITEMS = {
    "derive3": ("derive(ModelDescription(3))", 60),
    "derive4": ("derive(ModelDescription(4))", 120),
    "write3": ("write_model, 3 booms (lzeebe derive)", 90),
    "write4": ("write_model, 4 booms", None),
    "all": ("write_all: whole lzeebe derive, 3 + 4", None),
}


def run_child(item: str) -> tuple[float, float]:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        res = subprocess.run(
            [sys.executable, "-c", CHILD, item, tmp], capture_output=True, text=True
        )
        wall = time.perf_counter() - t0
    if res.returncode != 0:
        raise SystemExit(f"{item} failed:\n{res.stderr}")
    return json.loads(res.stdout.strip().splitlines()[-1])["call"], wall


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--items", nargs="+", choices=list(ITEMS), default=list(ITEMS))
    args = ap.parse_args(argv)
    print(machine_line(f"{args.repeat} repeats, each in a fresh process"))
    calls = {k: [] for k in args.items}
    walls = {k: [] for k in args.items}
    for r in range(args.repeat):
        for item in args.items:
            call, wall = run_child(item)
            calls[item].append(call)
            walls[item].append(wall)
            print(
                f"  repeat {r + 1}/{args.repeat} {item:8s} call {call:7.2f} s, "
                f"process {wall:7.2f} s",
                flush=True,
            )
    print(f"\n{'item':42s} {'median s':>9s} {'min s':>8s} {'process median s':>17s}  target")
    for item in args.items:
        label, target = ITEMS[item]
        med = statistics.median(calls[item])
        verdict = "" if target is None else f"< {target} s: {'met' if med < target else 'NOT met'}"
        print(
            f"{label:42s} {med:9.2f} {min(calls[item]):8.2f} "
            f"{statistics.median(walls[item]):17.2f}  {verdict}"
        )


if __name__ == "__main__":
    main()
