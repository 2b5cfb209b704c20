"""The route a user would otherwise take: SymPy ``lambdify`` of the derived equations in Euler
angles, ẋ by ``numpy.linalg.solve``, integrated by ``solve_ivp(DOP853)`` between the switches."""

from __future__ import annotations

import time

import numpy as np
import sympy as sp
from _common import repeat_timed
from scipy.integrate import DOP853, solve_ivp

import lzeebe

from .cases import Case
from .point import Point


class CountedDOP853(DOP853):
    """scipy's DOP853 unchanged, counting accepted steps (solve_ivp does not report them)."""

    accepted = 0

    def _step_impl(self):
        """DOP853's step; one more accepted step if it succeeds."""
        ok, message = super()._step_impl()
        if ok:
            type(self).accepted += 1
        return ok, message


def euler_equations(d):
    """(states, [A_dyn], {Q*; N*}) of the derivation `d`, the direction cosines and the Sun's
    body components written in Euler angles."""
    s = d.symbols
    to_theta = dict(zip(s.dcm, d["ell_euler"], strict=True))
    sun = dict(zip(s.sun, d["sun_body"].xreplace(to_theta), strict=True))
    a_dyn = d["A_dyn"].xreplace(sun).xreplace(to_theta)
    x_dyn = sp.Matrix.vstack(d["Q_star"], d["N_star"]).xreplace(sun).xreplace(to_theta)
    states = list(s.p) + list(s.omega) + list(s.q) + list(s.theta)
    return states, a_dyn, x_dyn


def check_order(states, s, euler) -> None:
    """Exit if the derivation's state or parameter order is not generated/'s Euler model's."""
    if [str(v) for v in states] != euler.states or [str(v) for v in s.parameters] != [
        str(v) for v in euler.parameters
    ]:
        raise SystemExit("the derivation's state or parameter order differs from generated/")


def numpy_rhs(d, states, a_dyn, x_dyn):
    """rhs(t, x, p, ν) → ẋ: lambdify (NumPy, cse=True) of [A_dyn], {X} and θ̇, then solve."""
    s = d.symbols
    lam = sp.lambdify(
        [states, s.t, s.parameters, s.nu],
        [a_dyn, x_dyn, d["theta_rates"]],
        modules="numpy",
        cse=True,
    )
    nq = len(s.q)

    def rhs(t, x, pvec, nu):
        """ẋ = ([A]⁻¹{X}, ṗ = q, θ̇)."""
        a, xx, th = lam(x, t, pvec, nu)
        acc = np.linalg.solve(a, np.asarray(xx, dtype=float).ravel())
        return np.concatenate([acc, x[:nq], np.asarray(th, dtype=float).ravel()])

    return rhs


def build_lambdify(euler):
    """(rhs, derive s, substitution + lambdify s): the Euler-angle equations from the
    derivation, lambdified as a user would."""
    t0 = time.perf_counter()
    d = lzeebe.derive(3)  # imports SymPy and the derivation: counted in the derive time
    t1 = time.perf_counter()
    states, a_dyn, x_dyn = euler_equations(d)
    check_order(states, d.symbols, euler)
    rhs = numpy_rhs(d, states, a_dyn, x_dyn)
    return rhs, t1 - t0, time.perf_counter() - t1


def on_output_grid(grid: list, t_out: np.ndarray) -> np.ndarray:
    """Which instants of `grid` are output instants."""
    return np.isclose(grid, t_out[:, None], rtol=0, atol=1e-9).any(axis=0)


def dop853_run(case: Case, rhs, pvec, rtol, atol):
    """(states at the output instants, nfev, accepted steps): solve_ivp segment by segment
    between the schedule's segment ends, ν constant on each (the schedule's ν mid-segment)."""
    xs, xcur, nfev = [case.x0["euler"]], case.x0["euler"], 0
    for ta, tb in zip(case.bounds[:-1], case.bounds[1:], strict=True):
        nu = case.schedule.nu(0.5 * (ta + tb))
        grid = [tt for tt in case.t_out if ta < tt < tb] + [tb]
        sol = solve_ivp(
            rhs,
            (ta, tb),
            xcur,
            method=CountedDOP853,
            t_eval=grid,
            rtol=rtol,
            atol=atol,
            args=(pvec, nu),
        )
        nfev += sol.nfev
        if sol.status != 0:
            break
        xs += list(sol.y.T[on_output_grid(grid, case.t_out)])
        xcur = sol.y[:, -1]
    return np.array(xs), nfev, CountedDOP853.accepted


def lambdify_point(case: Case, rhs, euler, rtol, atol, repeat=3) -> Point:
    """The lambdify + DOP853 route at (rtol, atol), timed."""
    pvec = case.parameters(euler)

    def run():
        CountedDOP853.accepted = 0
        w0 = time.perf_counter()
        out = dop853_run(case, rhs, pvec, rtol, atol)
        return out, time.perf_counter() - w0

    (xs, nfev, steps), wall, n = repeat_timed(run, repeat)
    route = "SymPy lambdify + solve_ivp DOP853"
    finished = len(xs) == len(case.t_out)
    return Point(route, f"{rtol:.0e}", wall, n, steps, nfev, xs, "euler", finished)
