"""This runtime's integrators on a case, timed: DOP853 (the default), CVODES and RK4-Gill."""

from __future__ import annotations

from _common import repeat_timed

import lzeebe

from .cases import Case
from .point import Point


def timed_runs(integrator, case: Case, model, repeat: int):
    """(last Integration, median wall, runs) of ``integrator.integrate`` on the case, each run
    timed by its own ``wall_s`` (the integration loop)."""
    p, x0 = case.parameters(model), case.x0[model.form]

    def run():
        r = integrator.integrate(model, p, x0, case.schedule)
        return r, r.wall_s

    return repeat_timed(run, repeat)


def to_point(route: str, tol: str, r, wall: float, runs: int, model, finished: bool) -> Point:
    """A Point from an Integration `r` of the runtime on `model`, and its timing."""
    return Point(route, tol, wall, runs, r.steps, r.rhs_evaluations, r.x, model.form, finished)


def cvodes_point(case: Case, model, rtol, atol, method="adams", repeat=3) -> Point:
    """``lzeebe.Cvodes`` at (rtol, atol) with the linear multistep `method`."""
    cv = lzeebe.Cvodes(rtol=rtol, atol=atol, method=method, quiet=True)
    r, wall, runs = timed_runs(cv, case, model, repeat)
    finished = r.finished and len(r.t) == len(case.t_out)
    route = f"runtime CVODES {method}, {model.form}"
    return to_point(route, f"{rtol:.0e}", r, wall, runs, model, finished)


def dop853_point(case: Case, model, rtol, atol, repeat=3, max_step_s=10.0) -> Point:
    """``lzeebe.Dop853`` at (rtol, atol) with the scenario default's longest step: what
    ``integrator = "auto"`` runs on a compiled model."""
    dp = lzeebe.Dop853(rtol=rtol, atol=atol, max_step_s=max_step_s)
    r, wall, runs = timed_runs(dp, case, model, repeat)
    finished = r.finished and len(r.t) == len(case.t_out)
    return to_point(f"runtime DOP853, {model.form}", f"{rtol:.0e}", r, wall, runs, model, finished)


def rk4_adaptive_point(case: Case, model, rtol, atol, repeat=3) -> Point:
    """``lzeebe.RK4Gill`` with step doubling at (rtol, atol), from the scenario's rk4_step_s."""
    rk = lzeebe.RK4Gill(rtol=rtol, atol=atol, step_s=case.scenario.run.rk4_step_s)
    r, wall, runs = timed_runs(rk, case, model, repeat)
    return to_point("runtime RK4-Gill adaptive", f"{rtol:.0e}", r, wall, runs, model, r.finished)


def rk4_fixed_point(case: Case, model, h, repeat=3) -> Point:
    """``lzeebe.RK4Gill`` with fixed steps h (its ν and breakpoints as in a run)."""
    rk = lzeebe.RK4Gill(step_s=h, adaptive=False)
    r, wall, runs = timed_runs(rk, case, model, repeat)
    return to_point("runtime RK4-Gill fixed step", f"h={h:g} s", r, wall, runs, model, r.finished)
