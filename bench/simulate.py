"""Time the integration of the 3-boom equations three ways, each against a tight reference run.

    .venv/bin/python bench/simulate.py [--quick] [--repeat 3]

Routes, side by side in one process, on the same scenarios, segments and output grid:

(a) this runtime: ``integrate_cvodes`` (CVODES on the generated, compiled f and ∂f/∂x), in its
    default quaternion form (also the Euler form, and BDF in the full sweep);
(b) what a user would otherwise do: SymPy ``lambdify`` (NumPy, cse=True) of the derived [A_dyn],
    {Q*; N*} and θ̇ = [Θ]⁻¹(ω − Ωℓ_c) in Euler angles, ẋ = numpy.linalg.solve, integrated by
    ``scipy.integrate.solve_ivp(method="DOP853")`` segment by segment between the shadow
    switches (accepted steps are counted by a subclass of DOP853 that only adds a counter);
(c) the runtime's RK4-Gill (``integrate_rk4gill``, step doubling; fixed steps as well).

Accuracy: the largest error over the output instants of p, ω, q and [ℓ] against a reference run
(CVODES at rtol 1e-13), each group divided by the reference's largest magnitude in that group.
The horizons keep the Euler form away from θ1 = ±90° and the reference converged: case2b over
2 orbits, case1 up to the first output instant where the reference has |θ1| > 60°.
"At equal accuracy": for each lambdify point, the runtime's time at the same error, interpolated
log-log on its (error, time) front. Also the full 20-orbit case1 at rtol 1e-9 against the 1 s
target. Benchmarks print figures; they are never tests.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import math
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
import scipy
import sympy as sp
from scipy.integrate import DOP853, solve_ivp

from lzeebe.manifest import REPO_ROOT
from lzeebe.runtime import model as rt_model
from lzeebe.runtime import simulate as rt
from lzeebe.runtime.params import euler_from_dcm
from lzeebe.runtime.scenario import load_scenario

SCENARIOS = REPO_ROOT / "scenarios"
TARGET_RATIO = 20.0
TARGET_CASE1_S = 1.0
THETA1_LIMIT_DEG = 60.0
REF_RTOL = 1e-13
GROUPS = ("p", "ω", "q", "ℓ")


def machine_line() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    return (
        f"machine: {platform.machine()}, nproc {os.cpu_count()}, {cpu}; load average {load}; "
        f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
        f"sympy {sp.__version__}, casadi {ca.__version__}"
    )


def load_models():
    """The generated quaternion and Euler models; if the manifest check refuses them (say,
    derivation/ was edited since generated/ was made), say so and time generated/ as it is: the
    agreement check below shows whether its equations are those the derivation gives now."""
    try:
        return rt.load_model(3, "quaternion"), rt.load_model(3, "euler")
    except rt_model.ModelError as exc:
        print(f"note: load_model refused generated/ ({exc})\n  → timing generated/ as it is.")
    keep = rt_model.check_manifest
    rt_model.check_manifest = lambda *args, **kwargs: None
    try:
        return rt.load_model(3, "quaternion"), rt.load_model(3, "euler")
    finally:
        rt_model.check_manifest = keep


# ---- one comparison case: scenario, horizon, segments, output grid ---------------------------


@dataclasses.dataclass
class Case:
    name: str
    res: rt.Resolved
    t_end: float
    t_out: np.ndarray
    bounds: list
    intervals: list
    x0: dict  # form → initial state


def make_case(name: str, quat, euler, t_end: float | None = None) -> Case:
    sc = load_scenario(SCENARIOS / f"{name}.toml", [])
    res = rt.resolve(sc)
    t_end = rt.run_duration_s(res) if t_end is None else t_end
    t_out = rt.output_times(t_end, sc["run"]["output_step_s"])
    bounds, intervals = rt._segments(res, t_end)
    x0 = {m.form: rt.initial_state(res, m, euler) for m in (quat, euler)}
    return Case(name, res, t_end, t_out, bounds, intervals, x0)


def with_run(res: rt.Resolved, **run) -> rt.Resolved:
    sc = dict(res.scenario)
    sc["run"] = {**sc["run"], **run}
    return dataclasses.replace(res, scenario=sc)


@dataclasses.dataclass
class Point:
    route: str
    tol: str
    wall: float
    runs: int
    steps: int
    nfev: int
    x: np.ndarray  # states at the output instants, in the route's form
    form: str
    finished: bool = True
    err: dict = dataclasses.field(default_factory=dict)
    t_worst: float = math.nan  # output instant of the largest error [s]

    @property
    def err_max(self) -> float:
        return max(self.err.values()) if self.err else math.inf


def repeat_timed(run, repeat: int):
    """run() → (result, wall); the last result and the median wall time: over `repeat` runs, more
    (up to 15) while they total under 0.5 s, and only one if the first takes over 10 s."""
    walls, out = [], None
    while True:
        out, wall = run()
        walls.append(wall)
        n = len(walls)
        if (n == 1 and wall > 10.0) or (n >= repeat and (sum(walls) >= 0.5 or n >= 15)):
            return out, statistics.median(walls), n


# ---- (a) this runtime: CVODES ------------------------------------------------------------------


def runtime_point(case: Case, model, rtol, atol, method="adams", repeat=3, label=None) -> Point:
    res = with_run(case.res, rtol=rtol, atol=atol, cvodes_method=method)

    def run():
        r = rt.integrate_cvodes(
            res, model, case.x0[model.form], case.t_out, case.bounds, case.intervals
        )
        return r, r.integration_wall_s

    r, wall, n = repeat_timed(run, repeat)
    label = label or f"runtime CVODES {method}, {model.form}"
    return Point(
        label,
        f"{rtol:.0e}",
        wall,
        n,
        r.steps,
        r.rhs_evaluations,
        r.x,
        model.form,
        r.finished and len(r.t) == len(case.t_out),
    )


# ---- (c) this runtime: RK4-Gill ----------------------------------------------------------------


def rk4_point(case: Case, model, rtol=None, atol=None, h=None, repeat=3) -> Point:
    if h is None:
        res = with_run(case.res, rtol=rtol, atol=atol)

        def run():
            r = rt.integrate_rk4gill(
                res, model, case.x0[model.form], case.t_out, case.bounds, case.intervals
            )
            return r, r.integration_wall_s

        r, wall, n = repeat_timed(run, repeat)
        return Point(
            "runtime RK4-Gill adaptive",
            f"{rtol:.0e}",
            wall,
            n,
            r.steps,
            r.rhs_evaluations,
            r.x,
            model.form,
            r.finished,
        )
    # Fixed steps: integrate_rk4gill itself (its ν and breakpoints), with adaptive=False and
    # h = rk4_step_s.
    res = with_run(case.res, rk4_step_s=h)
    keep = rt.rk4gill_integrate
    rt.rk4gill_integrate = functools.partial(keep, adaptive=False)

    def run():
        r = rt.integrate_rk4gill(
            res, model, case.x0[model.form], case.t_out, case.bounds, case.intervals
        )
        return r, r.integration_wall_s

    try:
        r, wall, n = repeat_timed(run, repeat)
    finally:
        rt.rk4gill_integrate = keep
    return Point(
        "runtime RK4-Gill fixed step",
        f"h={h:g} s",
        wall,
        n,
        r.steps,
        r.rhs_evaluations,
        r.x,
        model.form,
        r.finished,
    )


# ---- (b) the user's route: SymPy lambdify + SciPy solve_ivp(DOP853) -----------------------------


class CountedDOP853(DOP853):
    """scipy's DOP853 unchanged, counting accepted steps (solve_ivp does not report them)."""

    accepted = 0

    def _step_impl(self):
        ok, message = super()._step_impl()
        if ok:
            type(self).accepted += 1
        return ok, message


def build_lambdify(euler):
    """The Euler-angle equations from the derivation, lambdified as a user would; build times."""
    t0 = time.perf_counter()
    from lzeebe.derivation.derive import derive
    from lzeebe.derivation.model import ModelDescription

    d = derive(ModelDescription(3))
    t1 = time.perf_counter()
    s = d.symbols
    to_theta = dict(zip(s.dcm, d["ell_euler"], strict=True))
    sun = dict(zip(s.sun, d["sun_body"].xreplace(to_theta), strict=True))
    a_dyn = d["A_dyn"].xreplace(sun).xreplace(to_theta)
    x_dyn = sp.Matrix.vstack(d["Q_star"], d["N_star"]).xreplace(sun).xreplace(to_theta)
    states = list(s.p) + list(s.omega) + list(s.q) + list(s.theta)
    if [str(v) for v in states] != euler.states or [str(v) for v in s.parameters] != [
        str(v) for v in euler.parameters
    ]:
        raise SystemExit("the derivation's state or parameter order differs from generated/")
    lam = sp.lambdify(
        [states, s.t, s.parameters, s.nu],
        [a_dyn, x_dyn, d["theta_rates"]],
        modules="numpy",
        cse=True,
    )
    nq = len(s.q)

    def rhs(t, x, pvec, nu):
        a, xx, th = lam(x, t, pvec, nu)
        acc = np.linalg.solve(a, np.asarray(xx, dtype=float).ravel())
        return np.concatenate([acc, x[:nq], np.asarray(th, dtype=float).ravel()])

    return rhs, t1 - t0, time.perf_counter() - t1


def lambdify_point(case: Case, rhs, euler, rtol, atol, repeat=3) -> Point:
    pvec = case.res.vector(euler.parameters)

    def run():
        CountedDOP853.accepted = 0
        w0 = time.perf_counter()
        xs, xcur, nfev = [case.x0["euler"]], case.x0["euler"], 0
        for ta, tb in zip(case.bounds[:-1], case.bounds[1:], strict=True):
            nu = rt._nu(case.res, case.intervals, 0.5 * (ta + tb))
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
            on_grid = np.isclose(grid, case.t_out[:, None], rtol=0, atol=1e-9).any(axis=0)
            xs += list(sol.y.T[on_grid])
            xcur = sol.y[:, -1]
        return (np.array(xs), nfev, CountedDOP853.accepted), time.perf_counter() - w0

    (xs, nfev, steps), wall, n = repeat_timed(run, repeat)
    return Point(
        "SymPy lambdify + solve_ivp DOP853",
        f"{rtol:.0e}",
        wall,
        n,
        steps,
        nfev,
        xs,
        "euler",
        len(xs) == len(case.t_out),
    )


# ---- accuracy ------------------------------------------------------------------------------------


def common(x: np.ndarray, model) -> dict:
    """(p, ω, q, [ℓ]) at the output instants, whatever the attitude coordinates."""
    nq = 2 * model.n_booms
    rows = len(x)
    ell = np.array(model["dcm"].map(rows)(x.T)).T.reshape(rows, 3, 3).transpose(0, 2, 1)
    return {
        "p": x[:, :nq],
        "ω": x[:, nq : nq + 3],
        "q": x[:, nq + 3 : 2 * nq + 3],
        "ℓ": ell.reshape(rows, 9),
    }


def errors(a: dict, ref: dict) -> tuple[dict, int]:
    """Per group: max over instants and components of |a − ref| / max|ref|; the worst instant."""
    n = min(len(a["p"]), len(ref["p"]))
    per = {
        g: np.max(np.abs(a[g][:n] - ref[g][:n]), axis=1) / np.max(np.abs(ref[g])) for g in GROUPS
    }
    worst = np.max(np.stack(list(per.values())), axis=0)
    return {g: float(np.max(v)) for g, v in per.items()}, int(np.argmax(worst))


def front_time(points: list[Point], err: float) -> tuple[float | None, str]:
    """The time the route of `points` needs for error `err`, log-log on its Pareto front."""
    pts = [p for p in points if p.finished and p.err_max > 0]
    front = sorted(
        (p for p in pts if not any(o.err_max <= p.err_max and o.wall < p.wall for o in pts)),
        key=lambda p: p.err_max,
    )
    if not front or err < front[0].err_max:
        return None, "beyond the runtime sweep"
    if err >= front[-1].err_max:
        return front[-1].wall, "≥"  # the runtime's loosest point is already as accurate
    for lo, hi in zip(front[:-1], front[1:], strict=True):
        if lo.err_max <= err <= hi.err_max:
            w = math.log(err / lo.err_max) / math.log(hi.err_max / lo.err_max)
            return math.exp((1 - w) * math.log(lo.wall) + w * math.log(hi.wall)), ""
    return None, "?"


# ---- printing ------------------------------------------------------------------------------------


def print_table(points: list[Point]):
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


def compare(case: Case, quat, euler, lam_rhs, args) -> None:
    period = case.res.orbital_period_s
    print(
        f"\n=== {case.name}: {case.t_end:.0f} s = {case.t_end / period:.2f} orbits, "
        f"{len(case.t_out)} output instants, {len(case.bounds) - 1} segments ==="
    )
    models = {"quaternion": quat, "euler": euler}
    ref = runtime_point(case, quat, REF_RTOL, REF_RTOL * 1e-3, repeat=1)
    ref_c = common(ref.x, quat)
    th1 = np.degrees(np.max(np.abs(euler_from_dcm(ref_c["ℓ"].reshape(-1, 3, 3))[:, 0])))
    checks = [
        ("CVODES adams rtol 1e-12", runtime_point(case, quat, 1e-12, 1e-15, repeat=1)),
        (
            "CVODES bdf   rtol 1e-13",
            runtime_point(case, quat, REF_RTOL, REF_RTOL * 1e-3, "bdf", repeat=1),
        ),
    ]
    unc = 0.0
    print(
        f"reference: CVODES adams, quaternion, rtol {REF_RTOL:g}, atol {REF_RTOL * 1e-3:g} "
        f"({ref.steps} steps, {ref.wall:.3f} s); max |θ1| over the horizon {th1:.1f}°"
    )
    for label, p in checks:
        e, _ = errors(common(p.x, quat), ref_c)
        unc = max(unc, max(e.values()))
        print(f"  check {label} vs reference: " + ", ".join(f"{g} {v:.1e}" for g, v in e.items()))
    print(f"  → the reference's own uncertainty (largest of the checks): {unc:.1e}")

    rt_points, other = [], []
    for rtol in args.rt_tols:
        rt_points.append(runtime_point(case, quat, rtol, rtol * 1e-3, repeat=args.repeat))
    for rtol in args.rt_tols:
        other.append(runtime_point(case, euler, rtol, rtol * 1e-3, repeat=args.repeat))
    if not args.quick:
        for rtol in args.rt_tols[::2]:
            other.append(runtime_point(case, quat, rtol, rtol * 1e-3, "bdf", repeat=args.repeat))
    rk = [rk4_point(case, quat, rtol, rtol * 1e-3, repeat=args.repeat) for rtol in args.rk_tols]
    rk += [rk4_point(case, quat, h=h, repeat=args.repeat) for h in args.rk_steps]
    lam = [
        lambdify_point(case, lam_rhs, euler, rtol, rtol * 1e-3, repeat=args.repeat)
        for rtol in args.lam_tols
    ]
    all_points = rt_points + other + rk + lam
    for p in all_points:
        p.err, k = errors(common(p.x, models[p.form]), ref_c)
        p.t_worst = case.t_out[k] / period
    print(
        f"(atol = 1e-3·rtol throughout; wall = median over 'runs'; errors are max over the "
        f"output instants of |x − x_ref| / max|x_ref| per group; reference uncertainty "
        f"{unc:.0e})"
    )
    print_table(all_points)

    print(
        f"\nat equal accuracy ({case.name}): lambdify + DOP853 vs this runtime "
        f"(CVODES adams, quaternion; also its Euler form)"
    )
    euler_pts = [p for p in other if p.form == "euler"]
    print(
        f"{'tol':>7s} {'err max':>8s} {'lambdify s':>11s} {'runtime s':>10s} {'ratio':>9s} "
        f"{'runtime euler s':>16s} {'ratio':>9s}"
    )
    verdicts = []
    for p in lam:
        cells = []
        for pts in (rt_points, euler_pts):
            t_rt, note = front_time(pts, p.err_max)
            if t_rt is None:
                cells += [f"{'—':>10s}", f"{note}"]
            else:
                cells += [f"{t_rt:10.4f}", f"{note}{p.wall / t_rt:8.1f}×"]
        below = p.err_max < unc
        print(
            f"{p.tol:>7s} {p.err_max:8.1e} {p.wall:11.3f} {cells[0]} {cells[1]:>9s} "
            f"{cells[2]:>16s} {cells[3]:>9s}"
            + ("  (error below the reference's uncertainty: not counted)" if below else "")
        )
        t_rt, note = front_time(rt_points, p.err_max)
        if t_rt is not None and not below:
            verdicts.append((p.wall / t_rt, note, p.err_max))
    if verdicts:
        worst = min(verdicts)
        ok = "met" if worst[0] >= TARGET_RATIO else "NOT met"
        print(
            f"target ≥ {TARGET_RATIO:g}× at equal accuracy: smallest ratio {worst[1]}"
            f"{worst[0]:.1f}× at error {worst[2]:.1e} — {ok}"
        )


def case1_full(quat, euler, repeat: int) -> None:
    case = make_case("case1", quat, euler)
    period = case.res.orbital_period_s
    run = case.res.scenario["run"]
    print(
        f"\n=== case1, full run: {case.t_end / period:.0f} orbits, rtol {run['rtol']:g}, "
        f"atol {run['atol']:g}, CVODES {run['cvodes_method']}, {run['attitude']} ==="
    )
    rt.integrate_cvodes(
        case.res, quat, case.x0["quaternion"], case.t_out, case.bounds, case.intervals
    )  # warm-up
    walls, r = [], None
    for _ in range(repeat):
        r = rt.integrate_cvodes(
            case.res, quat, case.x0["quaternion"], case.t_out, case.bounds, case.intervals
        )
        walls.append(r.integration_wall_s)
    med = statistics.median(walls)
    print(
        f"integrate_cvodes: median {med:.3f} s over {repeat} runs (min {min(walls):.3f}, max "
        f"{max(walls):.3f}); {r.steps} steps, {r.rhs_evaluations} RHS evaluations, "
        f"{len(case.bounds) - 1} segments; finished {r.finished}"
    )
    # Integrator construction, counted in integration_wall_s: one ca.integrator per segment.
    ode = rt_model.ode_function(quat)
    x, t = ca.MX.sym("x", quat.nx), ca.MX.sym("t")
    pp = ca.MX.sym("pp", len(quat.parameters) + 1)
    dae = {"x": x, "t": t, "p": pp, "ode": ode(x, t, pp[:-1], pp[-1])}
    w0 = time.perf_counter()
    for _ in range(10):
        ca.integrator("probe", "cvodes", dae, 0.0, [1.0], {"abstol": 1e-12, "reltol": 1e-9})
    build = (time.perf_counter() - w0) / 10
    print(
        f"  of which building one ca.integrator ≈ {build * 1e3:.2f} ms × "
        f"{len(case.bounds) - 1} segments = {build * (len(case.bounds) - 1):.3f} s"
    )
    with tempfile.TemporaryDirectory() as tmp:
        summary = rt.simulate(case.res.scenario, Path(tmp), quiet=True)
    ok = (
        "met"
        if med < TARGET_CASE1_S and summary["integration_wall_s"] < TARGET_CASE1_S
        else ("NOT met")
    )
    print(
        f"lzeebe simulate (one run, summary.json): integration_wall_s "
        f"{summary['integration_wall_s']:.3f} s, steps {summary['steps']}, rhs_evaluations "
        f"{summary['rhs_evaluations']}, total_wall_s {summary['total_wall_s']:.2f} s "
        f"(csv {summary['csv_wall_s']:.2f} s, plots {summary['plot_wall_s']:.2f} s)"
    )
    print(f"target: integration under {TARGET_CASE1_S:g} s — median {med:.3f} s — {ok}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sweeps, case2b only")
    ap.add_argument("--repeat", type=int, default=3, help="repeats of each timed run (median)")
    args = ap.parse_args(argv)
    if args.quick:
        args.rt_tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
        args.rk_tols, args.rk_steps = [1e-6, 1e-8], [2.0]
        args.lam_tols, cases = [1e-6, 1e-9], ["case2b"]
    else:
        args.rt_tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]
        args.rk_tols, args.rk_steps = [1e-6, 1e-8, 1e-10], [4.0, 2.0, 1.0]
        args.lam_tols, cases = [1e-6, 1e-8, 1e-10, 1e-12], ["case2b", "case1"]
    w_start = time.perf_counter()
    print(machine_line())
    quat, euler = load_models()
    print(f"generated model: {quat.folder.name}, backend {quat.backend}")
    lam_rhs, t_derive, t_lambdify = build_lambdify(euler)
    print(
        f"lambdify route, one-off build: derive(ModelDescription(3)) {t_derive:.1f} s, "
        f"substitution + lambdify(cse=True) {t_lambdify:.1f} s"
    )

    # The two right-hand sides must be the same equations (generated/ may be stale).
    probe = make_case("case2b", quat, euler)
    pvec = probe.res.vector(euler.parameters)
    xs = np.concatenate(
        [1e-3 * np.arange(1, 7), [1e-4, -2e-4, 1.2e-3], 1e-2 * np.arange(1, 7), [0.1, -0.2, 0.3]]
    )
    f_gen = np.array(euler["f"](xs, 1234.5, pvec, 1.0)).ravel()
    diff = np.max(np.abs(lam_rhs(1234.5, xs, pvec, 1.0) - f_gen)) / np.max(np.abs(f_gen))
    print(f"agreement of the lambdified ẋ with generated euler f at a generic state: {diff:.1e}")
    for fn, label in (
        (lambda: lam_rhs(1234.5, xs, pvec, 1.0), "lambdify + numpy solve"),
        (
            lambda: np.array(euler["f"](xs, 1234.5, pvec, 1.0)).ravel(),
            "generated f called from Python (as RK4-Gill does)",
        ),
    ):
        fn()
        w0 = time.perf_counter()
        for _ in range(2000):
            fn()
        print(f"  one ẋ evaluation, {label}: {(time.perf_counter() - w0) / 2000 * 1e6:.1f} µs")

    for name in cases:
        if name == "case1":
            pre = make_case("case1", quat, euler, 5 * probe.res.orbital_period_s)
            r = runtime_point(pre, quat, REF_RTOL, REF_RTOL * 1e-3, repeat=1)
            th1 = np.abs(euler_from_dcm(common(r.x, quat)["ℓ"].reshape(-1, 3, 3))[:, 0])
            over = np.nonzero(th1 > math.radians(THETA1_LIMIT_DEG))[0]
            t_end = pre.t_out[over[0] - 1] if over.size else pre.t_end
            case = make_case("case1", quat, euler, float(t_end))
        else:
            case = make_case(name, quat, euler, 2 * probe.res.orbital_period_s)
        compare(case, quat, euler, lam_rhs, args)
    case1_full(quat, euler, 5)
    load = ", ".join(f"{v:.2f}" for v in os.getloadavg())
    print(f"\nbenchmark wall time {time.perf_counter() - w_start:.0f} s; load average {load}")


if __name__ == "__main__":
    main()
