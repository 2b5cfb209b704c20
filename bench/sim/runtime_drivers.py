"""This runtime's integrators on a case, timed: CVODES and RK4-Gill (step doubling, fixed)."""

from __future__ import annotations

from _common import repeat_timed

from . import lzeebe_api as lz
from .cases import Case, with_run
from .point import Point


def timed_runs(integrate, res: lz.Resolved, case: Case, model, repeat: int):
    """(last result, median wall, runs) of integrate(res, model, x0, t_out, bounds, intervals),
    each run timed by its own ``integration_wall_s``."""

    def run():
        r = integrate(res, model, case.x0[model.form], case.t_out, case.bounds, case.intervals)
        return r, r.integration_wall_s

    return repeat_timed(run, repeat)


def to_point(route: str, tol: str, r, wall: float, runs: int, model, finished: bool) -> Point:
    """A Point from a run result `r` of the runtime on `model`, and its timing."""
    return Point(route, tol, wall, runs, r.steps, r.rhs_evaluations, r.x, model.form, finished)


def cvodes_point(case: Case, model, rtol, atol, method="adams", repeat=3) -> Point:
    """``integrate_cvodes`` at (rtol, atol) with the linear multistep `method`."""
    res = with_run(case.res, rtol=rtol, atol=atol, cvodes_method=method)
    r, wall, runs = timed_runs(lz.integrate_cvodes, res, case, model, repeat)
    finished = r.finished and len(r.t) == len(case.t_out)
    route = f"runtime CVODES {method}, {model.form}"
    return to_point(route, f"{rtol:.0e}", r, wall, runs, model, finished)


def rk4_adaptive_point(case: Case, model, rtol, atol, repeat=3) -> Point:
    """``integrate_rk4gill`` with step doubling at (rtol, atol)."""
    res = with_run(case.res, rtol=rtol, atol=atol)
    r, wall, runs = timed_runs(lz.integrate_rk4gill, res, case, model, repeat)
    return to_point("runtime RK4-Gill adaptive", f"{rtol:.0e}", r, wall, runs, model, r.finished)


def rk4_fixed_point(case: Case, model, h, repeat=3) -> Point:
    """``integrate_rk4gill`` itself (its ν and breakpoints) with fixed steps h = rk4_step_s."""
    res = with_run(case.res, rk4_step_s=h)
    with lz.rk4gill_fixed_steps():
        r, wall, runs = timed_runs(lz.integrate_rk4gill, res, case, model, repeat)
    return to_point("runtime RK4-Gill fixed step", f"h={h:g} s", r, wall, runs, model, r.finished)
