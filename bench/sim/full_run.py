"""The full case1 run (20 orbits, its own tolerances) against the 1 s integration target."""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import casadi as ca

from . import lzeebe_api as lz
from .cases import Case, make_case
from .config import TARGET_CASE1_S


def cvodes_walls(case: Case, quat, repeat: int):
    """(walls, last result) of `repeat` integrate_cvodes runs of the case, after one warm-up."""

    def run():
        return lz.integrate_cvodes(
            case.res, quat, case.x0["quaternion"], case.t_out, case.bounds, case.intervals
        )

    run()  # warm-up
    walls, r = [], None
    for _ in range(repeat):
        r = run()
        walls.append(r.integration_wall_s)
    return walls, r


def integrator_build_s(quat) -> float:
    """The time to build one ca.integrator on the ODE (integrate_cvodes builds one a segment,
    counted in integration_wall_s), mean of 10."""
    ode = lz.ode_function(quat)
    x, t = ca.MX.sym("x", quat.nx), ca.MX.sym("t")
    pp = ca.MX.sym("pp", len(quat.parameters) + 1)
    dae = {"x": x, "t": t, "p": pp, "ode": ode(x, t, pp[:-1], pp[-1])}
    w0 = time.perf_counter()
    for _ in range(10):
        ca.integrator("probe", "cvodes", dae, 0.0, [1.0], {"abstol": 1e-12, "reltol": 1e-9})
    return (time.perf_counter() - w0) / 10


def simulate_summary(case: Case) -> dict:
    """The summary.json of one ``simulate()`` run of the case, into a temporary folder."""
    with tempfile.TemporaryDirectory() as tmp:
        return lz.simulate(case.res.scenario, Path(tmp), quiet=True)


def print_header(case: Case) -> None:
    """=== case1, full run: orbits, tolerances, method, form ==="""
    period = case.res.orbital_period_s
    run = case.res.scenario["run"]
    print(
        f"\n=== case1, full run: {case.t_end / period:.0f} orbits, rtol {run['rtol']:g}, "
        f"atol {run['atol']:g}, CVODES {run['cvodes_method']}, {run['attitude']} ==="
    )


def print_summary(summary: dict) -> None:
    """The figures of simulate()'s summary.json."""
    print(
        f"lzeebe simulate (one run, summary.json): integration_wall_s "
        f"{summary['integration_wall_s']:.3f} s, steps {summary['steps']}, rhs_evaluations "
        f"{summary['rhs_evaluations']}, total_wall_s {summary['total_wall_s']:.2f} s "
        f"(csv {summary['csv_wall_s']:.2f} s, plots {summary['plot_wall_s']:.2f} s)"
    )


def case1_full(quat, euler, repeat: int) -> None:
    """Time and print the full case1: integrate_cvodes (median of `repeat`), the integrator
    construction in it, one simulate() run, and the target."""
    case = make_case("case1", quat, euler)
    print_header(case)
    walls, r = cvodes_walls(case, quat, repeat)
    med = statistics.median(walls)
    print(
        f"integrate_cvodes: median {med:.3f} s over {repeat} runs (min {min(walls):.3f}, max "
        f"{max(walls):.3f}); {r.steps} steps, {r.rhs_evaluations} RHS evaluations, "
        f"{case.n_segments} segments; finished {r.finished}"
    )
    build = integrator_build_s(quat)
    print(
        f"  of which building one ca.integrator ≈ {build * 1e3:.2f} ms × "
        f"{case.n_segments} segments = {build * case.n_segments:.3f} s"
    )
    summary = simulate_summary(case)
    print_summary(summary)
    met = med < TARGET_CASE1_S and summary["integration_wall_s"] < TARGET_CASE1_S
    ok = "met" if met else "NOT met"
    print(f"target: integration under {TARGET_CASE1_S:g} s — median {med:.3f} s — {ok}")
