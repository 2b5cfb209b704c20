"""The full case1 run (20 orbits, its own tolerances) against the 1 s integration target."""

from __future__ import annotations

import statistics
import tempfile

import lzeebe

from .cases import Case, make_case
from .config import TARGET_CASE1_S

BUILD_PROBE_S = 1.0  # the length of the one-segment run that probes the per-segment set-up


def scenario_integrator(case: Case) -> lzeebe.Cvodes:
    """CVODES at the scenario's [run] rtol, atol and cvodes_method (whatever its integrator)."""
    run = case.scenario.run
    return lzeebe.Cvodes(rtol=run.rtol, atol=run.atol, method=run.cvodes_method, quiet=True)


def cvodes_walls(case: Case, quat, repeat: int):
    """(walls, last Integration) of `repeat` Cvodes runs of the case, after one warm-up."""
    cv, p, x0 = scenario_integrator(case), case.parameters(quat), case.x0["quaternion"]

    def run():
        return cv.integrate(quat, p, x0, case.schedule)

    run()  # warm-up
    walls, r = [], None
    for _ in range(repeat):
        r = run()
        walls.append(r.wall_s)
    return walls, r


def segment_setup_s(case: Case, quat) -> float:
    """An upper bound on what Cvodes spends setting up one segment: the wall time of a whole
    Cvodes run over a one-segment schedule of BUILD_PROBE_S (the ODE function, one
    ca.integrator and the few steps of 1 s), mean of 10. (The ca.integrator construction alone
    would need the runtime's ODE function with its custom Jacobian, which is not public.)"""
    cv, p, x0 = scenario_integrator(case), case.parameters(quat), case.x0["quaternion"]
    probe = lzeebe.SunlitSchedule.for_spacecraft(
        case.craft, t_end_s=BUILD_PROBE_S, output_step_s=BUILD_PROBE_S
    )
    cv.integrate(quat, p, x0, probe)  # warm-up
    return statistics.mean(cv.integrate(quat, p, x0, probe).wall_s for _ in range(10))


def simulate_summary(case: Case) -> dict:
    """The summary.json of one ``lzeebe.simulate`` run of the case with the same CVODES (not
    the scenario's ``integrator = "auto"``), into a temporary folder."""
    with tempfile.TemporaryDirectory() as tmp:
        return lzeebe.simulate(case.scenario, out=tmp, integrator=scenario_integrator(case)).summary


def print_header(case: Case) -> None:
    """=== case1, full run: orbits, tolerances, method, form ==="""
    run = case.scenario.run
    print(
        f"\n=== case1, full run: {case.t_end / case.period:.0f} orbits, rtol {run.rtol:g}, "
        f"atol {run.atol:g}, CVODES {run.cvodes_method}, {run.attitude} ==="
    )


def print_summary(summary: dict) -> None:
    """The figures of simulate()'s summary.json."""
    print(
        f"lzeebe.simulate (one run, {summary['integrator']}, summary.json): integration_wall_s "
        f"{summary['integration_wall_s']:.3f} s, steps {summary['steps']}, rhs_evaluations "
        f"{summary['rhs_evaluations']}, total_wall_s {summary['total_wall_s']:.2f} s "
        f"(output {summary['output_wall_s']:.2f} s: csv {summary['csv_wall_s']:.2f} s, "
        f"plots {summary['plot_wall_s']:.2f} s)"
    )


def case1_full(quat, euler, repeat: int) -> None:
    """Time and print the full case1: Cvodes.integrate (median of `repeat`), the per-segment
    set-up in it, one simulate() run, and the target."""
    case = make_case("case1", quat, euler)
    print_header(case)
    walls, r = cvodes_walls(case, quat, repeat)
    med = statistics.median(walls)
    print(
        f"Cvodes.integrate: median {med:.3f} s over {repeat} runs (min {min(walls):.3f}, max "
        f"{max(walls):.3f}); {r.steps} steps, {r.rhs_evaluations} RHS evaluations, "
        f"{case.n_segments} segments; finished {r.finished}"
    )
    setup = segment_setup_s(case, quat)
    print(
        f"  of which setting up a segment ≤ {setup * 1e3:.2f} ms (a {BUILD_PROBE_S:g} s "
        f"one-segment run) × {case.n_segments} segments = {setup * case.n_segments:.3f} s"
    )
    summary = simulate_summary(case)
    print_summary(summary)
    met = med < TARGET_CASE1_S and summary["integration_wall_s"] < TARGET_CASE1_S
    ok = "met" if met else "NOT met"
    print(f"target: integration under {TARGET_CASE1_S:g} s — median {med:.3f} s — {ok}")
