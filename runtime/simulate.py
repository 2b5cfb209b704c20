"""``lzeebe simulate``: scenario → integration → trajectory.csv, params.json, summary.json, plots.

The shadow switching instants depend on time alone (Eq. 78): they are found before integrating
and the integration is split there, so no step straddles the switch of the radiation force.
Whatever was computed is written even when the run stops early (Ctrl-C, integrator failure,
the Euler form nearing θ1 = ±90°); ``summary.json`` says where and why.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from . import cfunc, outputs, shadow
from .model import GeneratedModel, ModelError, load_model, ode_function
from .params import Resolved, euler_from_dcm, quaternion_from_dcm, resolve
from .rk4gill import integrate as rk4gill_integrate
from .scenario import ScenarioError, load_scenario

EULER_LIMIT_RAD = math.radians(85.0)
EULER_CHECK_S = 5.0  # the Euler form is checked against EULER_LIMIT_RAD at least this often
CHUNK_ORBITS = 1.0  # longest stretch handed to CVODES in one call (Ctrl-C is seen between calls)


@dataclass
class RunResult:
    t: np.ndarray
    x: np.ndarray  # (n, nx)
    nu: np.ndarray
    finished: bool
    stopped_reason: str | None
    steps: int = 0
    rhs_evaluations: int = 0
    integration_wall_s: float = 0.0
    extra: dict = field(default_factory=dict)


def output_times(t_end: float, step: float) -> np.ndarray:
    n = int(math.floor(t_end / step + 1e-9))
    t = np.arange(n + 1) * step
    if t_end - t[-1] > 1e-9 * max(1.0, t_end):
        t = np.append(t, t_end)
    return t


def run_duration_s(res: Resolved) -> float:
    run = res.scenario["run"]
    return run["duration_s"] if "duration_s" in run else run["orbits"] * res.orbital_period_s


def initial_state(res: Resolved, model: GeneratedModel, euler: GeneratedModel) -> np.ndarray:
    """x(0) in the model's state order, from [initial] of the scenario."""
    ini, n = res.scenario["initial"], 2 * len(res.modes)
    theta = np.radians(ini["theta_deg"])
    if "tip_deflection_m" in ini:
        phis = np.repeat([m.phi_tip for m in res.modes], 2)
        q = np.asarray(ini["tip_deflection_m"], dtype=float) / phis
    else:
        q = np.asarray(ini["q"], dtype=float)
    p_rate = np.asarray(ini["q_rate"], dtype=float)
    pvec = res.vector(euler.parameters)
    xe = np.concatenate([np.zeros(n + 3), q, theta])
    ell = np.array(euler.call("dcm", xe))
    if ini["frame"] == "inertial":
        omega = np.zeros(3)
    else:
        # θ̇ = [Θ]⁻¹(ω − Ωℓ_c) (Eq. 57): the block ∂θ̇/∂ω of the generated ∂f/∂x is [Θ]⁻¹.
        xe[:n] = p_rate
        jac = np.array(euler.call("jac_f_x", xe, 0.0, pvec, 0.0))
        theta_inv = jac[2 * n + 3 :, n : n + 3]
        omega = np.linalg.solve(theta_inv, np.radians(ini["theta_rate_deg_s"]))
        omega = omega + res.orbital_rate_rad_s * ell[:, 2]
    att = theta if model.form == "euler" else quaternion_from_dcm(ell)
    return np.concatenate([p_rate, omega, q, att])


def _segments(res: Resolved, t_end: float) -> tuple[list[float], list[tuple[float, float]]]:
    """Integration boundaries in [0, t_end] (the shadow switches, and at most CHUNK_ORBITS apart)
    and the shadow intervals that start before t_end (not clipped at t_end)."""
    env = res.scenario["environment"]
    if env["shadow"] == "cylindrical":
        # Found past t_end, so that a run ending in shadow does not see a clipped "exit" there.
        horizon = t_end + res.orbital_period_s
        intervals = shadow.shadow_intervals(res.geometry, 0.0, horizon)
        switches = [t for iv in intervals for t in iv if 0.0 < t < t_end]
    else:
        intervals, switches = [], []
    chunk = CHUNK_ORBITS * res.orbital_period_s
    bounds = sorted(set([0.0, t_end, *switches, *np.arange(chunk, t_end, chunk)]))
    return bounds, intervals


def _nu(res: Resolved, intervals, t: float) -> float:
    if not res.scenario["environment"]["radiation"]:
        return 0.0
    # half-open [enter, exit): a step that starts at a switch sees the state after it
    return 0.0 if any(a <= t < b for a, b in intervals) else 1.0


def euler_limit_message(theta1: float, t: float) -> str:
    return (
        f"|θ1| reached {math.degrees(abs(theta1)):.1f}° at t = {t:.6g} s: the Euler form is "
        'singular at ±90°; use [run] attitude = "quaternion" for tumbling runs'
    )


class _Cvodes:
    """CVODES over one span at a time, with the generated Jacobian; counts steps and time."""

    def __init__(self, res, model, quiet=False):
        run = res.scenario["run"]
        self.pvec = res.vector(model.parameters)
        ode = ode_function(model)
        x = ca.MX.sym("x", model.nx)
        t = ca.MX.sym("t")
        pp = ca.MX.sym("pp", len(self.pvec) + 1)
        self.dae = {"x": x, "t": t, "p": pp, "ode": ode(x, t, pp[:-1], pp[-1])}
        self.opts = {
            "abstol": run["atol"],
            "reltol": run["rtol"],
            "max_num_steps": 1_000_000,
            "linear_multistep_method": run["cvodes_method"],
            "newton_scheme": "direct",
            "disable_internal_warnings": bool(quiet),
        }
        self.steps = self.nfev = 0
        self.wall = 0.0

    def __call__(self, ta: float, grid: list[float], x0: np.ndarray, nu: float) -> np.ndarray:
        """States at the instants ``grid`` (all > ta), one row each; RuntimeError on failure."""
        w0 = time.perf_counter()
        try:
            integ = ca.integrator("cvodes_run", "cvodes", self.dae, ta, grid, self.opts)
            out = integ(x0=x0, p=np.append(self.pvec, nu))
            st = integ.stats()
            self.steps += int(st.get("nsteps", 0))
            self.nfev += int(st.get("nfevals", 0))
        finally:
            self.wall += time.perf_counter() - w0
        return np.array(out["xf"]).T


def integrate_cvodes(
    res, model, x0, t_out, bounds, intervals, progress=None, quiet=False
) -> RunResult:
    """CVODES segment by segment (shadow switches are segment ends). The Euler form is checked
    every EULER_CHECK_S against |θ1| → 90°; on a failure the segment is redone one output
    interval at a time, so every instant reached before it is kept."""
    cv = _Cvodes(res, model, quiet)
    euler = model.form == "euler"
    ts, xs, nus = [t_out[0]], [x0], [_nu(res, intervals, t_out[0])]
    reason = None
    xcur = x0

    def accept(grid, xf, nu):
        """Keep the output instants of (grid, xf); return a reason to stop, or None."""
        for tt, xx in zip(grid, xf, strict=True):
            if euler and abs(xx[-3]) > EULER_LIMIT_RAD:
                return euler_limit_message(xx[-3], tt)
            if not np.all(np.isfinite(xx)):
                return f"the state became non-finite near t = {tt:.6g} s"
            if np.any(np.isclose(t_out, tt, rtol=0, atol=1e-9)):
                ts.append(tt)
                xs.append(xx)
                nus.append(nu)
        return None

    try:
        for ta, tb in zip(bounds[:-1], bounds[1:], strict=True):
            grid = sorted({tt for tt in t_out if ta < tt < tb} | {tb})
            if euler:
                grid = sorted(set(grid) | set(np.arange(ta, tb, EULER_CHECK_S)[1:]))
            nu = _nu(res, intervals, 0.5 * (ta + tb))
            try:
                xf = cv(ta, grid, xcur, nu)
            except RuntimeError as exc:
                # Redo the segment instant by instant to keep what can be reached.
                reason = None
                t_prev, x_prev = ta, xcur
                for tt in grid:
                    try:
                        xx = cv(t_prev, [tt], x_prev, nu)
                    except RuntimeError:
                        break
                    reason = accept([tt], xx, nu)
                    if reason:
                        break
                    t_prev, x_prev = tt, xx[-1]
                reason = reason or (
                    f"CVODES failed after t = {t_prev:.6g} s (in the segment {ta:.6g}–{tb:.6g} s): "
                    f"{str(exc).splitlines()[-1] if str(exc) else exc}"
                )
                break
            reason = accept(grid, xf, nu)
            if reason:
                break
            xcur = xf[-1]
            if progress is not None:
                progress(tb)
    except KeyboardInterrupt:
        reason = f"interrupted by the user (Ctrl-C) after t = {ts[-1]:.6g} s"
    return RunResult(
        np.array(ts),
        np.array(xs),
        np.array(nus),
        reason is None,
        reason,
        cv.steps,
        cv.nfev,
        cv.wall,
    )


def integrate_rk4gill(
    res, model, x0, t_out, bounds, intervals, progress=None, quiet=False
) -> RunResult:
    """The report's Runge–Kutta–Gill with step doubling, landing on the shadow switches."""
    run = res.scenario["run"]
    pvec = res.vector(model.parameters)
    switches = [t for a, b in intervals for t in (a, b) if t_out[0] < t < t_out[-1]]
    cf = cfunc.compiled_function(model, "f")  # the compiled C through ctypes, if compiled
    if cf is not None:

        def rhs(t, y):
            return cf(y, t, pvec, _nu(res, intervals, t))

    else:
        f = model["f"]

        def rhs(t, y):
            return np.array(f(y, t, pvec, _nu(res, intervals, t))).ravel()

    rows: list[tuple[float, np.ndarray]] = []
    stopped = {"reason": None}

    def callback(t, y):
        if model.form == "euler" and abs(y[-3]) > EULER_LIMIT_RAD:
            stopped["reason"] = euler_limit_message(y[-3], t)
            return
        rows.append((t, np.array(y, copy=True)))
        if progress is not None:
            progress(t)

    w0 = time.perf_counter()
    try:
        out = rk4gill_integrate(
            rhs,
            t_out,
            x0,
            h0=run["rk4_step_s"],
            rtol=run["rtol"],
            atol=run["atol"],
            breakpoints=switches,
            callback=callback,
            should_stop=lambda: stopped["reason"],
        )
        steps, nfev = out.steps, out.rhs_evaluations
        reason = None if out.finished else (stopped["reason"] or out.message)
    except KeyboardInterrupt:
        steps = nfev = 0
        reason = f"interrupted by the user (Ctrl-C) after t = {rows[-1][0]:.6g} s"
    wall = time.perf_counter() - w0
    t = np.array([r[0] for r in rows])
    x = np.array([r[1] for r in rows])
    nus = np.array([_nu(res, intervals, tt) for tt in t])
    return RunResult(t, x, nus, reason is None, reason, steps, nfev, wall)


def trajectory_table(res: Resolved, model: GeneratedModel, run: RunResult) -> np.ndarray:
    """One row per output instant, in the columns of :func:`outputs.trajectory_columns`."""
    n = len(res.modes)
    nq = 2 * n
    rows = len(run.t)
    cols = outputs.trajectory_columns(n)
    table = np.zeros((rows, len(cols)))
    if rows == 0:
        return table
    pvec = res.vector(model.parameters)
    xt = run.x.T
    ell = np.array(model["dcm"].map(rows)(xt)).T.reshape(rows, 3, 3).transpose(0, 2, 1)
    theta = run.x[:, -3:] if model.form == "euler" else euler_from_dcm(ell)
    theta = np.unwrap(theta, axis=0)
    _, defl = model["tips"].map(rows)(xt, pvec)
    # map() lays the 2 × n blocks side by side: column r·n + i is boom i at instant r.
    defl = np.array(defl).reshape(2, rows, n).transpose(1, 2, 0).reshape(rows, 2 * n)
    jac = np.array(model["jacobi"].map(rows)(xt, run.t, pvec)).ravel()
    geom = res.geometry if res.scenario["environment"]["shadow"] == "cylindrical" else None
    dark = np.asarray(shadow.in_shadow(geom, run.t), dtype=float) if geom else np.zeros(rows)
    table[:, 0] = run.t
    table[:, 1:4] = theta
    table[:, 4:7] = run.x[:, nq : nq + 3]
    table[:, 7 : 7 + nq] = run.x[:, nq + 3 : 2 * nq + 3]
    table[:, 7 + nq : 7 + 2 * nq] = run.x[:, :nq]
    table[:, 7 + 2 * nq : 7 + 3 * nq] = defl
    table[:, -2] = dark
    table[:, -1] = jac
    return table


def simulate(scenario: dict, out_dir: Path, quiet: bool = False) -> dict:
    """Run one resolved scenario; write every output; return the summary."""
    t_start = time.perf_counter()
    run_cfg = scenario["run"]
    res = resolve(scenario)
    n = len(scenario["booms"])
    model = load_model(n, run_cfg["attitude"])
    euler = model if model.form == "euler" else load_model(n, "euler", keys=["dcm", "jac_f_x"])
    x0 = initial_state(res, model, euler)
    t_end = run_duration_s(res)
    t_out = output_times(t_end, run_cfg["output_step_s"])
    bounds, intervals = _segments(res, t_end)
    out_dir.mkdir(parents=True, exist_ok=True)
    outputs.atomic_write_json(out_dir / "params.json", {**scenario, "derived": res.derived_json()})

    bar = None
    if not quiet and sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(
            total=round(t_end / res.orbital_period_s, 2),
            unit="orbit",
            file=sys.stderr,
            desc=scenario["name"],
            bar_format="{l_bar}{bar}| {n:.2f}/{total} orbits",
        )

    def progress(t):
        if bar is not None:
            bar.n = round(t / res.orbital_period_s, 2)
            bar.refresh()

    integrate = integrate_rk4gill if run_cfg["integrator"] == "rk4-gill" else integrate_cvodes
    try:
        run = integrate(res, model, x0, t_out, bounds, intervals, progress, quiet=quiet)
    finally:
        if bar is not None:
            bar.close()

    w0 = time.perf_counter()
    columns = outputs.trajectory_columns(n)
    table = trajectory_table(res, model, run)
    outputs.write_trajectory_csv(out_dir / "trajectory.csv", columns, table)
    csv_wall = time.perf_counter() - w0
    w0 = time.perf_counter()
    shown = [(a, b) for a, b in intervals if a <= run.t[-1]] if len(run.t) else []
    outputs.plot_run(out_dir, scenario["name"], columns, table, res.orbital_period_s, shown)
    plot_wall = time.perf_counter() - w0
    first_tip = columns.index("tip_v1_m")
    tips = table[:, first_tip : first_tip + 2 * n]
    h = table[:, columns.index("jacobi_J")]
    summary = {
        "finished": run.finished,
        "stopped_reason": run.stopped_reason,
        "t_end_s": float(run.t[-1]) if len(run.t) else 0.0,
        "t_requested_s": t_end,
        "orbits_completed": float(run.t[-1] / res.orbital_period_s) if len(run.t) else 0.0,
        "integration_wall_s": run.integration_wall_s,
        "csv_wall_s": csv_wall,
        "plot_wall_s": plot_wall,
        "total_wall_s": time.perf_counter() - t_start,
        "steps": run.steps,
        "rhs_evaluations": run.rhs_evaluations,
        "max_tip_deflection_m": float(np.max(np.abs(tips))) if tips.size else 0.0,
        "shadow_entries": sum(
            1 for a, _ in intervals if 0.0 < a <= (run.t[-1] if len(run.t) else 0)
        ),
        "final_theta_rad": table[-1, 1:4].tolist() if len(table) else [],
        "integrator": run_cfg["integrator"],
        "attitude": model.form,
        "backend": model.backend,
        "jacobi_relative_drift": (
            float(np.max(np.abs(h - h[0])) / max(abs(h[0]), np.finfo(float).tiny))
            if len(h)
            else 0.0
        ),
    }
    if model.form == "quaternion" and len(run.x):
        norms = np.linalg.norm(run.x[:, -4:], axis=1)
        summary["quaternion_norm_drift"] = float(np.max(np.abs(norms - 1.0)))
    outputs.atomic_write_json(out_dir / "summary.json", summary)
    return summary


def run_command(args) -> int:
    """The CLI entry: a user's mistake is a message on stderr and exit code 2, no traceback."""
    overrides = list(args.set)
    if args.orbits is not None:
        overrides.append(f"run.orbits={args.orbits}")
    try:
        scenario = load_scenario(args.scenario, overrides)
        out_dir = Path(args.out) if args.out else Path("runs") / scenario["name"]
        summary = simulate(scenario, out_dir, quiet=args.quiet)
    except (ScenarioError, ModelError) as exc:
        print(f"lzeebe simulate: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        state = "finished" if summary["finished"] else f"stopped: {summary['stopped_reason']}"
        print(
            f"{scenario['name']}: {state}; t = {summary['t_end_s']:.1f} s "
            f"({summary['orbits_completed']:.2f} orbits), integration "
            f"{summary['integration_wall_s']:.2f} s, {summary['steps']} steps; "
            f"max tip deflection {summary['max_tip_deflection_m']:.3g} m; wrote {out_dir}/"
        )
    return 0 if summary["finished"] else 1
