"""Long runs: the cost per orbit and the peak memory of ``lzeebe simulate`` against run length.

    .venv/bin/python bench/long_runs.py [--quick] [--repeat K] [--budget S]

Case 1 is run at N = 20, 200 and 2000 orbits (``--quick``: 20 and 200), each run a separate
process, ``lzeebe simulate case1 --orbits N --out TMP --quiet``, so that its peak RSS is its
own: as shipped (``integrator = "auto"``: DOP853 where the model is compiled), with
``--set run.integrator="cvodes"``, and with ``--set run.integrator="rk4-gill"`` at the looser
RK4_SET tolerances. Per orbit: the integration (summary.json ``integration_wall_s``, the
whole integration loop), the output (``output_wall_s``: table rows, trajectory.csv, summary,
plots) and the whole run (``total_wall_s``); also the process's wall time and peak RSS.
A run that takes longer than ``--budget`` seconds is interrupted (SIGINT, as Ctrl-C: it writes
everything computed so far and a summary.json that says where it stopped) and its figures are
per orbit over the orbits it completed.

Then the targets: the cost per orbit at the longest run against 20 orbits (≤ 1.3×), the peak RSS
at the longest run (< 400 MB), and the ``make simulate`` time of Case 1 over 20 orbits, from 5
``lzeebe simulate case1 --quiet --out TMP`` processes: the median of summary.json's
``total_wall_s`` (≤ 1.2 s; the issue's "total wall", which its table splits into the
integration, the CSV, the plots and the rest: the interpreter's start-up and imports are not in
it), the median output_wall_s against integration_wall_s (the output below the integration), and
for reference the median of the whole processes' wall time.

Peak RSS: ``ru_maxrss`` of each child from ``os.wait4`` (the child's own rusage, unlike
``RUSAGE_CHILDREN``, which is the largest of all children so far); without ``os.wait4``,
``/usr/bin/time -f %M`` if present; else not shown. A run that writes its files also starts
a helper process that draws the plots (and forks once, on a machine of two cores or more, so
that two processes draw); their peak RSS (the same for any run length: they hold only the
plots' min/max envelope) is measured once, as the largest descendant of a fresh process that
runs one ``lzeebe.simulate(..., out=...)``, and the memory target is checked against the run's
own peak plus twice that (an upper bound: the drawing processes' peaks and the run's need not
coincide, and a fork shares its pages with the helper).
Benchmarks print figures; never tests.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from _common import load_average, machine_line

import lzeebe

ORBITS = (20, 200, 2000)
ORBITS_QUICK = (20, 200)
# RK4-Gill looser than case1's rtol 1e-9: there it takes about 1.2 s an orbit (40 min for 2000)
RK4_RTOL, RK4_ATOL = 1e-7, 1e-10


def num(x: float) -> str:
    """1e-07 as 1e-7."""
    return f"{x:g}".replace("e-0", "e-").replace("e+0", "e+")


RK4_SET = ('run.integrator="rk4-gill"', f"run.rtol={num(RK4_RTOL)}", f"run.atol={num(RK4_ATOL)}")
TARGET_PER_ORBIT_RATIO = 1.3  # cost per orbit, longest run ÷ 20 orbits
TARGET_RSS_MB = 400.0  # peak RSS of the longest run
TARGET_MAKE_SIMULATE_S = 1.2  # summary.json total_wall_s of `lzeebe simulate case1 --quiet`
MAKE_SIMULATE_RUNS = 5
GRACE_S = 120.0  # after SIGINT, how long a run may take to write what it has


def integrators(shipped: str) -> dict:
    """label → the --set overrides of each integrator's runs: case1 as shipped (`shipped` is
    the integrator its summary.json names), CVODES, RK4-Gill."""
    run = lzeebe.load_scenario("case1").run
    tols = f"rtol {num(run.rtol)}, atol {num(run.atol)}"
    cap = f", max step {num(run.max_step_s)} s" if shipped == "dop853" and run.max_step_s else ""
    return {
        f'case1 as shipped (integrator = "{run.integrator}": {shipped}{cap}, {tols})': (),
        f"CVODES ({run.cvodes_method}, {tols})": ('run.integrator="cvodes"',),
        f"RK4-Gill (step doubling, rtol {num(RK4_RTOL)}, atol {num(RK4_ATOL)})": RK4_SET,
    }


def lzeebe_command() -> list[str]:
    """The venv's ``lzeebe`` console script (``python -m lzeebe`` where there is none)."""
    exe = shutil.which("lzeebe", path=str(Path(sys.executable).parent))
    return [exe] if exe else [sys.executable, "-m", "lzeebe"]


def rss_mb(ru_maxrss: int) -> float:
    """ru_maxrss in MB (kB on Linux, bytes on macOS)."""
    return ru_maxrss / (1024 * 1024 if sys.platform == "darwin" else 1024)


@dataclass
class Child:
    """One finished child process: exit status, wall time, peak RSS and whether the budget
    interrupted it."""

    returncode: int
    wall_s: float
    rss_mb: float | None
    interrupted: bool
    stderr: str


def run_child(cmd: list[str], budget_s: float | None = None) -> Child:
    """Run ``cmd``; interrupt it with SIGINT after ``budget_s`` (then SIGKILL after GRACE_S)."""
    use_time = not hasattr(os, "wait4") and Path("/usr/bin/time").is_file()
    with tempfile.TemporaryFile("w+") as err, tempfile.NamedTemporaryFile("r") as rss_file:
        if use_time:
            cmd = ["/usr/bin/time", "-f", "%M", "-o", rss_file.name, *cmd]
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        lock, state = threading.Lock(), {"done": False, "interrupted": False}

        def send(sig):
            with lock:
                if not state["done"]:
                    state["interrupted"] |= sig == signal.SIGINT
                    os.kill(proc.pid, sig)

        timers = []
        if budget_s is not None:
            timers = [
                threading.Timer(budget_s, send, (signal.SIGINT,)),
                threading.Timer(budget_s + GRACE_S, send, (signal.SIGKILL,)),
            ]
            for tm in timers:
                tm.daemon = True
                tm.start()
        rss = None
        if hasattr(os, "wait4"):
            _, status, usage = os.wait4(proc.pid, 0)
            wall = time.perf_counter() - t0
            with lock:
                state["done"] = True
            proc.returncode = os.waitstatus_to_exitcode(status)
            rss = rss_mb(usage.ru_maxrss)
        else:
            proc.wait()
            wall = time.perf_counter() - t0
            with lock:
                state["done"] = True
            if use_time:
                text = rss_file.read().strip().splitlines()
                rss = float(text[-1]) / 1024 if text and text[-1].isdigit() else None
        for tm in timers:
            tm.cancel()
        err.seek(0)
        return Child(proc.returncode, wall, rss, state["interrupted"], err.read())


@dataclass
class Measure:
    """One run of `lzeebe simulate`: its summary.json figures and its process."""

    orbits_asked: float
    orbits: float  # completed
    integration_s: float
    output_s: float
    total_s: float
    steps: int
    rhs_evaluations: int
    integrator: str
    finished: bool
    stopped_reason: str | None
    process_s: float
    rss_mb: float | None
    interrupted: bool

    def per_orbit(self, key: str) -> float:
        return getattr(self, key) / self.orbits


def simulate_case1(orbits: float, sets=(), budget_s: float | None = None) -> Measure:
    """``lzeebe simulate case1 --orbits N --out TMP --quiet [--set ...]`` in its own process."""
    with tempfile.TemporaryDirectory(prefix="lzeebe-long-") as tmp:
        out = Path(tmp) / "run"
        cmd = [*lzeebe_command(), "simulate", "case1", "--orbits", f"{orbits:g}"]
        cmd += ["--out", str(out), "--quiet"]
        for s in sets:
            cmd += ["--set", s]
        child = run_child(cmd, budget_s)
        summary_path = out / "summary.json"
        if child.returncode not in (0, 1) or not summary_path.is_file():
            raise SystemExit(
                f"{' '.join(cmd)}: exit status {child.returncode}, no summary.json\n{child.stderr}"
            )
        s = json.loads(summary_path.read_text(encoding="utf-8"))
    return Measure(
        orbits,
        float(s["orbits_completed"]),
        float(s["integration_wall_s"]),
        float(s["output_wall_s"]),
        float(s["total_wall_s"]),
        int(s["steps"]),
        int(s["rhs_evaluations"]),
        str(s["integrator"]),
        bool(s["finished"]),
        s.get("stopped_reason"),
        child.wall_s,
        child.rss_mb,
        child.interrupted,
    )


@dataclass
class Row:
    """The medians over the repeats of one (integrator, N)."""

    label: str
    orbits_asked: float
    runs: list

    def med(self, fn) -> float:
        return statistics.median(fn(m) for m in self.runs)

    @property
    def last(self) -> Measure:
        return self.runs[-1]

    @property
    def rss_mb(self) -> float | None:
        vals = [m.rss_mb for m in self.runs if m.rss_mb is not None]
        return statistics.median(vals) if vals else None

    def per_orbit_ms(self, key: str) -> float:
        return 1e3 * self.med(lambda m: m.per_orbit(key))


def print_table_head() -> None:
    head = (
        f"{'orbits':>7s} {'done':>8s} {'integr. ms/orb':>14s} {'output ms/orb':>13s} "
        f"{'total ms/orb':>12s} {'process s':>10s} {'peak RSS MB':>11s} {'steps/orbit':>11s}"
    )
    print(head)
    print("-" * len(head))


def print_row(r: Row) -> None:
    rss = "—" if r.rss_mb is None else f"{r.rss_mb:.0f}"
    m = r.last
    # an interrupted RK4-Gill run reports no steps (summary.json has 0): shown as —
    steps = f"{m.steps / m.orbits:11.0f}" if m.steps and m.orbits else f"{'—':>11s}"
    note = ""
    if not m.finished:
        why = "budget" if m.interrupted else (m.stopped_reason or "?")
        note = f"  (stopped: {why})"
    print(
        f"{r.orbits_asked:7g} {m.orbits:8.2f} {r.per_orbit_ms('integration_s'):14.1f} "
        f"{r.per_orbit_ms('output_s'):13.1f} {r.per_orbit_ms('total_s'):12.1f} "
        f"{r.med(lambda m: m.process_s):10.2f} {rss:>11s} {steps}{note}"
    )


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


_HELPER_RSS = (
    "import resource, sys, tempfile, lzeebe\n"
    "sc = lzeebe.load_scenario('case1', ['run.orbits=20'])\n"
    "with tempfile.TemporaryDirectory() as out:\n"
    "    lzeebe.simulate(sc, out=out)\n"
    "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
)


def plot_helper_rss_mb() -> float | None:
    """Peak RSS of the larger plots' helper process of a 20-orbit case1 run (RUSAGE_CHILDREN of
    the process that runs it: the largest of its children, which are only the helpers)."""
    out = subprocess.run([sys.executable, "-c", _HELPER_RSS], capture_output=True, text=True)
    last = out.stdout.strip().splitlines()[-1:] if out.returncode == 0 else []
    return rss_mb(int(last[0])) if last and last[0].isdigit() else None


def print_targets(
    rows: dict, make_walls: list, helper_rss: float | None, summaries: list[dict]
) -> None:
    """Per integrator: per-orbit cost, longest vs shortest run, and peak RSS at the longest;
    then the `make simulate`-like wall time."""
    print("\ntargets:")
    for label, rs in rows.items():
        short, long_ = rs[0], rs[-1]
        ratios = {
            k: long_.per_orbit_ms(k) / short.per_orbit_ms(k)
            for k in ("total_s", "integration_s", "output_s")
        }
        name = label.split(" (")[0]
        over = "" if long_.last.finished else f" (its first {long_.last.orbits:.0f} orbits)"
        print(
            f"  {name}: cost per orbit, {long_.orbits_asked:g}{over} vs "
            f"{short.orbits_asked:g} orbits: total {ratios['total_s']:.2f}× (integration "
            f"{ratios['integration_s']:.2f}×, output {ratios['output_s']:.2f}×) — "
            f"≤ {TARGET_PER_ORBIT_RATIO:g}×: {verdict(ratios['total_s'] <= TARGET_PER_ORBIT_RATIO)}"
        )
        rss = long_.rss_mb
        if rss is not None:
            both = rss + 2.0 * (helper_rss or 0.0)
            extra = "" if helper_rss is None else f", at most {both:.0f} MB with the plots' helpers"
            print(
                f"  {name}: peak RSS at {long_.orbits_asked:g} orbits {rss:.0f} MB{extra}"
                f" — < {TARGET_RSS_MB:g} MB: {verdict(both < TARGET_RSS_MB)}"
            )
    med = statistics.median(make_walls)
    total, integ, output = (
        statistics.median(float(s[k]) for s in summaries)
        for k in ("total_wall_s", "integration_wall_s", "output_wall_s")
    )
    print(
        f"  `make simulate`: lzeebe simulate case1 --quiet --out TMP (20 orbits), "
        f"{len(summaries)} processes, medians of summary.json: total_wall_s {total:.2f} s — ≤ "
        f"{TARGET_MAKE_SIMULATE_S:g} s: {verdict(total <= TARGET_MAKE_SIMULATE_S)}; "
        f"output_wall_s {output:.2f} s against integration_wall_s {integ:.2f} s — output below "
        f"integration: {verdict(output < integ)}"
    )
    print(
        f"    the whole processes (start-up and imports too): median {med:.2f} s (min "
        f"{min(make_walls):.2f}, max {max(make_walls):.2f})"
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="20 and 200 orbits only")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each (integrator, N): medians")
    ap.add_argument(
        "--budget",
        type=float,
        default=300.0,
        help="seconds a run may take before it is interrupted (default 300)",
    )
    args = ap.parse_args(argv)
    orbit_counts = ORBITS_QUICK if args.quick else ORBITS
    w_start = time.perf_counter()
    print(machine_line(f"{args.repeat} run(s) of each, medians; budget {args.budget:g} s a run"))
    print(
        "case1: `lzeebe simulate case1 --orbits N --out TMP --quiet [--set ...]`, one process a "
        "run; ms per completed orbit from summary.json, process wall and peak RSS of the child"
    )
    lzeebe_cmd = " ".join(lzeebe_command())
    # one short run first: compiles the generated C into the cache if it is not there yet, and
    # says which integrator case1's own [run] section comes to
    shipped = simulate_case1(0.01).integrator
    rows: dict = {}
    for label, sets in integrators(shipped).items():
        print(f"\n{label}" + (f": --set {' --set '.join(sets)}" if sets else ""))
        print_table_head()
        rows[label] = []
        for n in orbit_counts:
            runs = [simulate_case1(n, sets, args.budget) for _ in range(args.repeat)]
            rows[label].append(Row(label, n, runs))
            print_row(rows[label][-1])
    make_cmd = [*lzeebe_command(), "simulate", "case1", "--quiet", "--out"]
    make_walls, make_summaries = [], []
    for _ in range(MAKE_SIMULATE_RUNS):
        with tempfile.TemporaryDirectory(prefix="lzeebe-make-") as tmp:
            child = run_child([*make_cmd, str(Path(tmp) / "run")])
            if child.returncode != 0:
                raise SystemExit(f"{lzeebe_cmd} simulate case1 failed:\n{child.stderr}")
            make_walls.append(child.wall_s)
            summary = json.loads((Path(tmp) / "run" / "summary.json").read_text(encoding="utf-8"))
            make_summaries.append(summary)
    helper_rss = plot_helper_rss_mb()
    if helper_rss is not None:
        print(f"\nthe plots' helper processes: peak RSS {helper_rss:.0f} MB (the larger)")
    print_targets(rows, make_walls, helper_rss, make_summaries)
    print(
        f"\nbenchmark wall time {time.perf_counter() - w_start:.0f} s; load average "
        f"{load_average()}"
    )


if __name__ == "__main__":
    main()
