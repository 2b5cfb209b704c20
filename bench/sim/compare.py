"""One case end to end: its horizon, the reference and its uncertainty, the sweeps, the errors."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import report
from .accuracy import abs_theta1, common, errors, set_errors
from .cases import Case, make_case
from .config import REF_RTOL, THETA1_LIMIT_DEG, Sweep, atol_for
from .lambdify_route import lambdify_point
from .point import Point
from .runtime_drivers import cvodes_point, dop853_point, rk4_adaptive_point, rk4_fixed_point


def case1_horizon(quat, euler, period: float) -> float:
    """case1's horizon: the output instant before the reference first has |θ1| over
    THETA1_LIMIT_DEG, looked for over 5 orbits (all 5 if it never does)."""
    pre = make_case("case1", quat, euler, 5 * period)
    r = cvodes_point(pre, quat, REF_RTOL, atol_for(REF_RTOL), repeat=1)
    th1 = abs_theta1(common(r.x, quat))
    over = np.nonzero(th1 > math.radians(THETA1_LIMIT_DEG))[0]
    return float(pre.t_out[over[0] - 1] if over.size else pre.t_end)


def comparison_case(name: str, quat, euler, period: float) -> Case:
    """The case `name` over its comparison horizon: case1 by case1_horizon, others 2 orbits."""
    if name == "case1":
        return make_case("case1", quat, euler, case1_horizon(quat, euler, period))
    return make_case(name, quat, euler, 2 * period)


@dataclasses.dataclass
class Reference:
    """The reference run in common coordinates, and the checks that bound its own error."""

    point: Point
    common: dict
    max_theta1_deg: float
    checks: list  # (label, group → difference from the reference)

    @property
    def uncertainty(self) -> float:
        """The largest difference of any check from the reference."""
        return max([0.0] + [max(e.values()) for _, e in self.checks])


def reference(case: Case, quat) -> Reference:
    """CVODES Adams at REF_RTOL, checked against rtol 1e-12 and against BDF at REF_RTOL."""
    ref = cvodes_point(case, quat, REF_RTOL, atol_for(REF_RTOL), repeat=1)
    ref_c = common(ref.x, quat)
    th1 = np.degrees(np.max(abs_theta1(ref_c)))
    runs = [
        ("CVODES adams rtol 1e-12", cvodes_point(case, quat, 1e-12, 1e-15, repeat=1)),
        (
            "CVODES bdf   rtol 1e-13",
            cvodes_point(case, quat, REF_RTOL, atol_for(REF_RTOL), "bdf", repeat=1),
        ),
    ]
    checks = [(label, errors(common(p.x, quat), ref_c)[0]) for label, p in runs]
    return Reference(ref, ref_c, th1, checks)


def sweep_points(case: Case, quat, euler, lam_rhs, sw: Sweep) -> dict:
    """Every route over its sweep, in this order: "runtime" (DOP853, quaternion: the default),
    "other" (CVODES Adams, quaternion and Euler; BDF in the full sweep), "rk4" (step doubling,
    fixed), "lambdify"."""
    rep = sw.repeat
    rt_points = [dop853_point(case, quat, r, atol_for(r), repeat=rep) for r in sw.rt_tols]
    other = [cvodes_point(case, quat, r, atol_for(r), repeat=rep) for r in sw.rt_tols]
    other += [cvodes_point(case, euler, r, atol_for(r), repeat=rep) for r in sw.rt_tols]
    if not sw.quick:
        bdf = sw.rt_tols[::2]
        other += [cvodes_point(case, quat, r, atol_for(r), "bdf", repeat=rep) for r in bdf]
    rk = [rk4_adaptive_point(case, quat, r, atol_for(r), repeat=rep) for r in sw.rk_tols]
    rk += [rk4_fixed_point(case, quat, h, repeat=rep) for h in sw.rk_steps]
    lam = [lambdify_point(case, lam_rhs, euler, r, atol_for(r), repeat=rep) for r in sw.lam_tols]
    return {"runtime": rt_points, "other": other, "rk4": rk, "lambdify": lam}


def compare(case: Case, quat, euler, lam_rhs, sw: Sweep) -> None:
    """Run and print one case: the reference, the table of every route, equal accuracy."""
    report.print_case_header(case)
    ref = reference(case, quat)
    report.print_reference(ref.point, ref.max_theta1_deg, ref.checks, ref.uncertainty)
    pts = sweep_points(case, quat, euler, lam_rhs, sw)
    all_points = pts["runtime"] + pts["other"] + pts["rk4"] + pts["lambdify"]
    models = {"quaternion": quat, "euler": euler}
    set_errors(all_points, models, ref.common, case.t_out, case.period)
    report.print_table_note(ref.uncertainty)
    report.print_table(all_points)
    euler_pts = [p for p in pts["other"] if p.form == "euler"]
    report.print_equal_accuracy(
        case.name, pts["lambdify"], pts["runtime"], euler_pts, ref.uncertainty
    )
