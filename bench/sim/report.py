"""The printed output of one comparison case: header, reference, table, equal accuracy."""

from __future__ import annotations

from .accuracy import GROUPS, front_time, smallest_ratio
from .config import REF_RTOL, TARGET_RATIO, atol_for
from .point import Point


def print_case_header(case) -> None:
    """=== name: horizon, output instants, segments ==="""
    period = case.period
    print(
        f"\n=== {case.name}: {case.t_end:.0f} s = {case.t_end / period:.2f} orbits, "
        f"{len(case.t_out)} output instants, {case.n_segments} segments ==="
    )


def print_reference(ref: Point, max_theta1_deg: float, checks: list, unc: float) -> None:
    """The reference run, each check's difference from it, and the resulting uncertainty."""
    print(
        f"reference: CVODES adams, quaternion, rtol {REF_RTOL:g}, atol {atol_for(REF_RTOL):g} "
        f"({ref.steps} steps, {ref.wall:.3f} s); max |θ1| over the horizon {max_theta1_deg:.1f}°"
    )
    for label, e in checks:
        print(f"  check {label} vs reference: " + ", ".join(f"{g} {v:.1e}" for g, v in e.items()))
    print(f"  → the reference's own uncertainty (largest of the checks): {unc:.1e}")


def print_table_note(unc: float) -> None:
    """What the columns of the table mean."""
    print(
        f"(atol = 1e-3·rtol throughout; wall = median over 'runs'; errors are max over the "
        f"output instants of |x − x_ref| / max|x_ref| per group; reference uncertainty "
        f"{unc:.0e})"
    )


def print_table(points: list[Point]) -> None:
    """One row per point: route, tolerance, wall, runs, steps, RHS evaluations, errors."""
    head = (
        f"{'route':36s} {'tol':>9s} {'wall s':>9s} {'runs':>4s} {'steps':>8s} "
        f"{'RHS evals':>10s} "
        + " ".join(f"{'err ' + g:>8s}" for g in GROUPS)
        + f" {'err max':>8s} {'at orbit':>8s}"
    )
    print(head)
    print("-" * len(head))
    for p in points:
        errs = " ".join(f"{p.err[g]:8.1e}" for g in GROUPS)
        flag = "" if p.finished else "  (did not finish)"
        print(
            f"{p.route:36s} {p.tol:>9s} {p.wall:9.4f} {p.runs:4d} {p.steps:8d} {p.nfev:10d} "
            f"{errs} {p.err_max:8.1e} {p.t_worst:8.2f}{flag}"
        )


def equal_accuracy_cells(p: Point, fronts: tuple) -> list[str]:
    """For each route in `fronts`: its time at p's error and p's time ratio to it (or why not)."""
    cells = []
    for pts in fronts:
        t_rt, note = front_time(pts, p.err_max)
        if t_rt is None:
            cells += [f"{'—':>10s}", f"{note}"]
        else:
            cells += [f"{t_rt:10.4f}", f"{note}{p.wall / t_rt:8.1f}×"]
    return cells


def print_equal_accuracy(name: str, lam: list, rt_points: list, euler_pts: list, unc: float):
    """Per lambdify point: the runtime's time at the same error (quaternion and Euler forms) and
    the ratio; then the smallest ratio against the target."""
    print(
        f"\nat equal accuracy ({name}): lambdify + DOP853 vs this runtime "
        f"(DOP853, quaternion: the default; also CVODES adams, Euler form)"
    )
    print(
        f"{'tol':>7s} {'err max':>8s} {'lambdify s':>11s} {'runtime s':>10s} {'ratio':>9s} "
        f"{'runtime euler s':>16s} {'ratio':>9s}"
    )
    for p in lam:
        cells = equal_accuracy_cells(p, (rt_points, euler_pts))
        below = p.err_max < unc
        print(
            f"{p.tol:>7s} {p.err_max:8.1e} {p.wall:11.3f} {cells[0]} {cells[1]:>9s} "
            f"{cells[2]:>16s} {cells[3]:>9s}"
            + ("  (error below the reference's uncertainty: not counted)" if below else "")
        )
    print_ratio_verdict(smallest_ratio(lam, rt_points, unc))


def print_ratio_verdict(worst) -> None:
    """The smallest (ratio, note, error) at equal accuracy against TARGET_RATIO, if any."""
    if worst is None:
        return
    ok = "met" if worst[0] >= TARGET_RATIO else "NOT met"
    print(
        f"target ≥ {TARGET_RATIO:g}× at equal accuracy: smallest ratio {worst[1]}"
        f"{worst[0]:.1f}× at error {worst[2]:.1e} — {ok}"
    )
