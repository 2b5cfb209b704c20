#!/usr/bin/env python3
"""The evidence that the LZEEBE model is right: regenerate ``docs/validation.md`` and its plots.

    python validation/validate.py            # docs/validation.md, docs/img/validation_*.png
    python validation/validate.py --quick    # shorter runs, written to build/validation-quick/
    make validate                            # the full run

Six checks, each a section of the document with its numbers, its criterion and PASS/FAIL:

1. the Jacobi integral h of equations.md §9 (conservative: constant; damped: never increasing);
2. linear theory (§9) against ``lzeebe linearize`` (stiffened and nominal spacecraft);
3. the independent sympy.physics.mechanics derivation (cited: its pytest file is run here in a
   subprocess; this script itself never imports SymPy);
4. convergence: fixed-step Runge-Kutta-Gill at fourth order, CVODES as the tolerance tightens;
5. the report's cases 1, 2A and 2B (§8) on the nominal spacecraft, beside the report's words;
6. the boom mode (§7): βℓ against an independent Hermite finite-element model, the Rayleigh
   estimate, and the tip-mass boundary condition.

Nothing here tunes the model: every run uses the shipped scenarios, with only the overrides
stated in the document (the same ``--set`` strings the CLI takes).
"""

from __future__ import annotations

import argparse
import datetime as dt
import math
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy
import scipy.linalg
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from lzeebe.runtime import rk4gill, shadow
from lzeebe.runtime import simulate as sim
from lzeebe.runtime.linearize import linearize
from lzeebe.runtime.model import load_model
from lzeebe.runtime.modes import boom_mode, first_root
from lzeebe.runtime.outputs import read_trajectory_csv
from lzeebe.runtime.params import resolve
from lzeebe.runtime.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
INDEPENDENT_TEST = "tests/derivation/test_independent_mechanics.py"
DPI = 100


# --------------------------------------------------------------------------------------------
# Bookkeeping
# --------------------------------------------------------------------------------------------


@dataclass
class Row:
    """One line of the summary table."""

    check: str
    criterion: str
    measured: str
    passed: bool | None  # None: reported, no pass/fail criterion


@dataclass
class Section:
    title: str
    anchor: str
    rows: list[Row] = field(default_factory=list)
    body: list[str] = field(default_factory=list)
    wall_s: float = 0.0

    def add(self, *lines: str) -> None:
        self.body.extend(lines)


@dataclass
class Context:
    quick: bool
    out: Path  # the folder of validation.md
    img: Path  # the folder of the images
    runs: Path  # scratch folder of the simulation runs

    def img_rel(self, name: str) -> str:
        return os.path.relpath(self.img / name, self.out)


def verdict(ok: bool | None) -> str:
    return "—" if ok is None else ("**PASS**" if ok else "**FAIL**")


def fmt(x: float, digits: int = 4) -> str:
    """A number for a table: plain for moderate magnitudes, else scientific."""
    if x is None or not np.isfinite(x):
        return "—"
    if x == 0:
        return "0"
    if 1e-3 <= abs(x) < 1e5:
        return f"{x:.{digits}g}"
    return f"{x:.{max(digits - 1, 1)}e}"


def cell(text) -> str:
    """Table-cell text: a '|' inside a cell (as in |h0|) is escaped."""
    return str(text).replace("|", "\\|")


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return out + [""]


def cli_simulate(path: Path, overrides: list[str]) -> str:
    sets = " ".join(f"--set '{o}'" if "[" in o else f"--set {o}" for o in overrides)
    return f"lzeebe simulate {path.relative_to(ROOT)} {sets}".strip()


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------------------------
# Running the shipped pipeline
# --------------------------------------------------------------------------------------------


@dataclass
class Run:
    name: str
    scenario: dict
    summary: dict
    cols: dict  # column name → array
    period_s: float
    omega: float
    intervals: list[tuple[float, float]]
    command: str

    @property
    def t(self) -> np.ndarray:
        return self.cols["t_s"]

    @property
    def orbits(self) -> np.ndarray:
        return self.t / self.period_s

    def theta(self, k: int) -> np.ndarray:
        return self.cols[f"theta{k}_rad"]

    def tips(self) -> np.ndarray:
        names = [c for c in self.cols if c.startswith("tip_")]
        return np.column_stack([self.cols[c] for c in names])


def run_case(ctx: Context, scenario_file: str, overrides: list[str], tag: str) -> Run:
    """``lzeebe simulate`` through its Python entry point, then trajectory.csv read back."""
    path = SCENARIOS / scenario_file
    sc = load_scenario(path, overrides)
    out_dir = ctx.runs / tag
    w0 = time.perf_counter()
    summary = sim.simulate(sc, out_dir, quiet=True)
    log(f"  {tag}: {summary['orbits_completed']:.2f} orbits in {time.perf_counter() - w0:.1f} s")
    if not summary["finished"]:
        raise RuntimeError(f"{tag}: the run stopped early: {summary['stopped_reason']}")
    names, data = read_trajectory_csv(out_dir / "trajectory.csv")
    res = resolve(sc)
    t_end = summary["t_end_s"]
    intervals = (
        shadow.shadow_intervals(res.geometry, 0.0, t_end)
        if sc["environment"]["shadow"] == "cylindrical"
        else []
    )
    return Run(
        tag,
        sc,
        summary,
        {n: data[:, i] for i, n in enumerate(names)},
        res.orbital_period_s,
        res.orbital_rate_rad_s,
        list(intervals),
        cli_simulate(path, overrides),
    )


def shade(ax, run: Run) -> None:
    for a, b in run.intervals:
        ax.axvspan(a / run.period_s, b / run.period_s, color="0.85", lw=0, zorder=0)


def tilt_deg(run: Run) -> np.ndarray:
    """Angle between the body z axis and ±(orbit normal): arccos|c1 c2| (Eq. 10, ℓ_33)."""
    c = np.abs(np.cos(run.theta(1)) * np.cos(run.theta(2)))
    return np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))


def zero_crossing_period(t: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    """Mean spacing of upward zero crossings of y − mean(y) (linear interpolation)."""
    z = y - np.mean(y)
    k = np.nonzero((z[:-1] < 0) & (z[1:] >= 0))[0]
    tc = t[k] - z[k] * (t[k + 1] - t[k]) / (z[k + 1] - z[k])
    if len(tc) < 2:
        return float("nan"), len(tc)
    return float(np.mean(np.diff(tc))), len(tc)


def fft_peak_period(t: np.ndarray, y: np.ndarray, pad: int = 16) -> float:
    """Period of the largest spectral peak of y − mean(y) (Hann window, zero padding)."""
    dt_s = t[1] - t[0]
    z = (y - np.mean(y)) * np.hanning(len(y))
    n = pad * len(z)
    spec = np.abs(np.fft.rfft(z, n))
    freq = np.fft.rfftfreq(n, dt_s)
    k = int(np.argmax(spec[1:])) + 1
    return float(1.0 / freq[k])


# --------------------------------------------------------------------------------------------
# 1. Jacobi integral
# --------------------------------------------------------------------------------------------

JACOBI_BASE = [
    "environment.radiation=false",
    "environment.axial_stiffening=false",
    "initial.theta_rate_deg_s=[0.05,0.1,0.2]",
    "initial.q=[0.1,-0.05,0.08,0.03,-0.06,0.04]",
    "run.rtol=1e-12",
    "run.atol=1e-14",
]


def check_jacobi(ctx: Context) -> Section:
    sec = Section("1. Jacobi integral", "1-jacobi-integral")
    orbits = 2 if ctx.quick else 10
    base = JACOBI_BASE + [f"run.orbits={orbits}"]
    cons = run_case(ctx, "case2b.toml", base + ["environment.damping=false"], "jacobi_conservative")
    damp = run_case(ctx, "case2b.toml", base + ["environment.damping=true"], "jacobi_damped")

    h = cons.cols["jacobi_J"]
    h0 = h[0]
    drift = float(np.max(np.abs(h - h0)) / abs(h0))
    end_drift = float((h[-1] - h0) / abs(h0))
    ok_c = drift < 1e-9

    hd = damp.cols["jacobi_J"]
    hd0 = hd[0]
    inc = np.diff(hd)
    max_inc = float(max(inc.max(), 0.0) / abs(hd0))
    rise = float(np.max(hd - np.minimum.accumulate(hd)) / abs(hd0))
    loss = float((hd[-1] - hd0) / abs(hd0))
    n_up = int(np.sum(inc > 0))
    ok_d = max_inc <= 1e-10 and rise <= 1e-10
    tilt_max = float(np.max(tilt_deg(cons)))
    spin = float(np.max(np.abs(cons.cols["omega_z_rad_s"])))
    tip_max = float(np.max(np.abs(cons.tips())))

    fig = Figure(figsize=(8.5, 6.2))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(cons.orbits, (h - h0) / abs(h0), lw=0.6)
    ax1.set_ylabel("(h − h0)/|h0|")
    ax1.set_title(
        "radiation, damping, axial-force term off (rtol 1e-12, atol 1e-14); criterion ±1e-9",
        fontsize=10,
    )
    ax1.grid(alpha=0.3)
    ax2.plot(damp.orbits, hd, lw=0.9)
    ax2.set_ylabel("h  (J)")
    ax2.set_xlabel("time (orbits)")
    ax2.set_title("same start, structural damping on: h decreases")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_jacobi.png", dpi=DPI)

    sec.rows += [
        Row(
            "1a Jacobi integral, conservative",
            f"max |h − h0|/|h0| < 1e-9 over {orbits} orbits",
            f"{drift:.2e}",
            ok_c,
        ),
        Row(
            "1b Jacobi integral, damped",
            "h never increases (max step increase ≤ 1e-10 |h0|)",
            f"max increase {max_inc:.1e} |h0|; h fell {abs(loss):.3g} |h0|",
            ok_d,
        ),
    ]
    sec.add(
        "h = T2 − T0 + V of equations.md §9 (the `jacobi_J` column of trajectory.csv, evaluated",
        "by the generated `jacobi` function) is a constant of the motion when the Lagrangian has",
        "no explicit time: circular orbit, radiation off, damping off and the axial-force term",
        "off. The start is case 2B turning relative to the orbital axes (θ̇ = (0.05, 0.1, 0.2)",
        "°/s) with deflected booms: the body spins about z at up to "
        f"{spin / cons.omega:.1f} Ω and nutates (tilt up to {tilt_max:.1f}°).",
        "",
        "Commands (also run by this script):",
        "",
        "```",
        cons.command,
        damp.command,
        "```",
        "",
    )
    sec.add(
        *table(
            [
                "run",
                "orbits",
                "h0 (J)",
                "max abs(h − h0)/abs(h0)",
                "(h_end − h0)/abs(h0)",
                "max tilt (°)",
                "max ω_z (rad/s)",
                "max tip (m)",
                "quaternion norm drift",
                "steps",
            ],
            [
                [
                    "conservative",
                    fmt(cons.summary["orbits_completed"]),
                    fmt(h0, 8),
                    f"{drift:.2e}",
                    f"{end_drift:.2e}",
                    fmt(tilt_max),
                    fmt(spin),
                    fmt(tip_max),
                    f"{cons.summary.get('quaternion_norm_drift', float('nan')):.1e}",
                    str(cons.summary["steps"]),
                ],
            ],
        ),
        f"Criterion: max relative drift below 1e-9. Measured {drift:.2e}: {verdict(ok_c)}.",
        "",
        "With structural damping on (everything else the same) dh/dt = −Σ C_i (p²) ≤ 0:",
        "",
        *table(
            [
                "h0 (J)",
                "h_end (J)",
                "(h_end − h0)/abs(h0)",
                "increasing output steps",
                "max step increase / abs(h0)",
                "max rise above running min / abs(h0)",
            ],
            [
                [
                    fmt(hd0, 8),
                    fmt(hd[-1], 8),
                    f"{loss:.3e}",
                    f"{n_up} of {len(inc)}",
                    f"{max_inc:.1e}",
                    f"{rise:.1e}",
                ]
            ],
        ),
        f"Criterion: h never increases (any increase between the 10 s outputs at most 1e-10 "
        f"|h0|, the integration noise). {verdict(ok_d)}.",
        "",
        f"![Jacobi integral]({ctx.img_rel('validation_jacobi.png')})",
        "",
    )
    return sec


# --------------------------------------------------------------------------------------------
# 2. Linear theory
# --------------------------------------------------------------------------------------------

STIFF = ["booms.EI_N_m2=5e6", "environment.damping=false"]


def inertia_from_scenario(s: dict) -> tuple[float, float, float]:
    """Ix, Iy, Iz of the undeformed spacecraft, from the scenario's numbers alone (Eq. 36)."""
    h = s["hub"]["inertia_kg_m2"]
    ix, iy, iz = h["xx"], h["yy"], h["zz"]
    for b in s["booms"]:
        r0, ell = b["root_radius_m"], b["length_m"]
        j = b["mass_per_length_kg_m"] * ((r0 + ell) ** 3 - r0**3) / 3
        j += b["tip_mass_kg"] * (r0 + ell) ** 2
        beta = math.radians(b["angle_deg"])
        ix += j * math.sin(beta) ** 2
        iy += j * math.cos(beta) ** 2
        iz += j
    return ix, iy, iz


def rigid_out_of_plane(ix: float, iy: float, iz: float, omega: float) -> list[float]:
    """ω of s⁴ + s²Ω²(1 + 3k1 + k1k3) + 4Ω⁴k1k3 = 0 (equations.md §9), ascending."""
    k1, k3 = (iz - ix) / iy, (iz - iy) / ix
    b = 1 + 3 * k1 + k1 * k3
    d = math.sqrt(b * b - 16 * k1 * k3)
    return [omega * math.sqrt((b - d) / 2), omega * math.sqrt((b + d) / 2)]


def _entries(out: dict) -> list[dict]:
    rows = [dict(m, w=m["omega_rad_s"]) for m in out["modes"]]
    return rows + [dict(m, w=abs(m["eigenvalue"][1])) for m in out["non_oscillatory"]]


def _most(out: dict, group: str, n: int) -> list[dict]:
    rows = sorted(_entries(out), key=lambda m: -m["shares"][group])[:n]
    return sorted(rows, key=lambda m: m["w"])


def check_linear(ctx: Context) -> dict:
    sec = Section("2. Linear theory", "2-linear-theory")
    path = SCENARIOS / "case2a.toml"
    stiff_sc = load_scenario(path, STIFF)
    stiff = linearize(stiff_sc)
    omega = stiff["orbital_rate_rad_s"]
    ix, iy, iz = inertia_from_scenario(stiff_sc)
    expected = rigid_out_of_plane(ix, iy, iz, omega)
    got = _most(stiff, "yaw_roll", 2)
    rel = [abs(g["w"] - e) / e for g, e in zip(got, expected, strict=True)]
    pitch = max(_entries(stiff), key=lambda m: m["shares"]["pitch"])
    pitch_abs = math.hypot(*pitch["eigenvalue"])
    ok_oop = max(rel) < 1e-4
    ok_pitch = pitch_abs < 1e-4 * omega

    nom_sc = load_scenario(path)
    nom = linearize(nom_sc)
    w_modal = nom["boom_modal_omega_rad_s"]
    nom_oop = _most(nom, "yaw_roll", 2)
    nom_pitch = max(_entries(nom), key=lambda m: m["shares"]["pitch"])
    boom_modes = sorted(
        [m for m in nom["modes"] if m["shares"]["boom_in"] + m["shares"]["boom_out"] > 0.5],
        key=lambda m: m["omega_rad_s"],
    )
    cantilever = [m for m in boom_modes if m["omega_rad_s"] < 3 * w_modal[0]]
    shifts = [(m["omega_rad_s"] - w_modal[0]) / w_modal[0] for m in cantilever]
    zeta_expect = [
        b["damping_ratio"] * m.tip_ratio
        for b, m in zip(nom_sc["booms"], resolve(nom_sc).modes, strict=True)
    ]
    zeta_got = [m["damping_ratio"] for m in cantilever]
    ok_boom = max(abs(s) for s in shifts) < 0.01
    zeta_rel = max(abs(z - zeta_expect[0]) / zeta_expect[0] for z in zeta_got)
    ok_zeta = zeta_rel < 0.05

    sec.rows += [
        Row(
            "2a linear theory, stiff booms: out-of-plane ω",
            "within 1e-4 of §9 rigid formula",
            f"rel. diff {max(rel):.1e}",
            ok_oop,
        ),
        Row(
            "2b linear theory, stiff booms: pitch",
            "|λ| < 1e-4 Ω (neutral, equal booms)",
            f"|λ|/Ω = {pitch_abs / omega:.1e}",
            ok_pitch,
        ),
        Row(
            "2c nominal booms: cantilever-mode ω",
            "within 1 % of modal ω_i (§7)",
            f"shifts {min(shifts) * 100:+.2f} … {max(shifts) * 100:+.2f} %",
            ok_boom,
        ),
        Row(
            "2d nominal booms: modal damping ratio",
            "ζ(1 − Mφ(ℓ)²) of Eq. 88 within 5 %",
            f"{min(zeta_got):.5f} … {max(zeta_got):.5f} vs {zeta_expect[0]:.5f}",
            ok_zeta,
        ),
    ]
    sec.add(
        "`linearize` (runtime/linearize.py) finds the planar gravity-gradient equilibrium by",
        "Newton on the generated f(x) = 0 and takes the eigenvalues of the generated ∂f/∂x",
        "(radiation off). The rigid reference below is computed in this script from the",
        "scenario's numbers alone (Ix, Iy, Iz of Eq. 36 summed over the booms), not from the",
        "generated inertia.",
        "",
        "```",
        "lzeebe linearize scenarios/case2a.toml " + " ".join(f"--set {o}" for o in STIFF),
        "lzeebe linearize scenarios/case2a.toml",
        "```",
        "",
        f"**Stiffened spacecraft** (EI × 1e6 = 5e6 N·m², damping off). Ix = {ix:.6g}, "
        f"Iy = {iy:.6g}, Iz = {iz:.6g} kg·m², Ω = {omega:.7g} rad/s, "
        f"k1 = {(iz - ix) / iy:.6f}, k3 = {(iz - iy) / ix:.6f}.",
        "",
        *table(
            [
                "motion",
                "§9 rigid ω (rad/s)",
                "linearize ω (rad/s)",
                "rel. diff",
                "ω/Ω",
                "mode label",
            ],
            [
                [
                    f"out-of-plane {i + 1}",
                    f"{e:.8g}",
                    f"{g['w']:.8g}",
                    f"{r:.1e}",
                    f"{g['w'] / omega:.5f}",
                    g["label"],
                ]
                for i, (e, g, r) in enumerate(zip(expected, got, rel, strict=True))
            ]
            + [
                [
                    "pitch",
                    "0 (Ix = Iy)",
                    f"|λ| = {pitch_abs:.2e}",
                    "—",
                    f"{pitch_abs / omega:.1e}",
                    pitch["label"],
                ]
            ],
        ),
        f"Criteria: out-of-plane within 1e-4 relative: {verdict(ok_oop)}; pitch |λ| below "
        f"1e-4 Ω: {verdict(ok_pitch)}. (For this nearly planar body, k1 ≈ k3 ≈ 1, so the two",
        "out-of-plane frequencies are ≈ Ω and ≈ 2Ω: periods of one and one half orbit.)",
        "",
        "**Nominal spacecraft** (EI = 5 N·m², damping ζ = 0.01). Static deflection at the",
        "equilibrium (gravity gradient on booms 2 and 3, which are not along the local",
        "vertical): tip v = "
        + ", ".join(f"{v:.4g}" for v in nom["equilibrium"]["tip_deflection_m"][0::2])
        + " m for booms 1, 2, 3.",
        "",
    )
    rows = []
    for m in sorted(nom["modes"], key=lambda m: m["omega_rad_s"]):
        rows.append(
            [
                f"{m['omega_rad_s']:.6g}",
                f"{m['omega_rad_s'] / omega:.5g}",
                f"{m['period_s']:.6g}",
                f"{m['damping_ratio']:.3g}",
                m["label"],
            ]
        )
    for m in nom["non_oscillatory"]:
        re_, im_ = m["eigenvalue"]
        rows.append([f"λ = {re_:+.2e} {im_:+.2e}i", "—", "—", "—", f"{m['label']} ({m['kind']})"])
    sec.add(
        "All modes of the nominal linearization:",
        "",
        *table(["ω (rad/s)", "ω/Ω", "period (s)", "ζ", "label"], rows),
    )
    rig = nom["rigid_reference"]
    dpitch = nom["rigid_with_deformed_inertia"]["pitch"]["omega_rad_s"]
    rows = []
    for i, (r, m) in enumerate(
        zip(sorted(o["omega_rad_s"] for o in rig["out_of_plane"]), nom_oop, strict=True)
    ):
        rows.append(
            [f"out-of-plane {i + 1}", f"{r:.8g}", f"{m['w']:.8g}", f"{(m['w'] - r) / r:+.2e}"]
        )
    rows.append(
        [
            "pitch",
            "0",
            f"{nom_pitch['w']:.4g} (period "
            f"{2 * math.pi / nom_pitch['w'] / nom['orbital_period_s']:.3g} orbits)"
            if nom_pitch["w"] > 0
            else "0",
            "—",
        ]
    )
    sec.add(
        "How flexibility shifts the rigid frequencies:",
        "",
        *table(["motion", "rigid ω (rad/s)", "flexible ω (rad/s)", "rel. shift"], rows),
        "The out-of-plane (roll/yaw) frequencies move by a few parts in 1e6: the boom",
        f"frequency is ≈ {w_modal[0] / omega:.0f} times the orbital rate. Pitch, neutral for the",
        "rigid body with three equal booms, acquires a weak restoring stiffness from the static",
        "deflection of booms 2 and 3; putting the deformed inertia into the rigid pitch formula",
        f"would give {dpitch:.3g} rad/s, {dpitch / nom_pitch['w']:.1f} times the Jacobian's value "
        "(§9: the booms re-deflect as the body pitches).",
        "",
        "Boom modes against the modal ω_i of §7 (ω_i = "
        + ", ".join(f"{w:.6g}" for w in w_modal)
        + " rad/s):",
        "",
        *table(
            [
                "linearize ω (rad/s)",
                "shift from ω_i",
                "ζ (linearize)",
                "ζ(1 − Mφ(ℓ)²) (Eq. 88)",
                "label",
            ],
            [
                [
                    f"{m['omega_rad_s']:.6g}",
                    f"{s * 100:+.3f} %",
                    f"{m['damping_ratio']:.5f}",
                    f"{zeta_expect[0]:.5f}",
                    m["label"],
                ]
                for m, s in zip(cantilever, shifts, strict=True)
            ],
        ),
        "Three modes stay within a fraction of a percent of the cantilever frequency: the",
        "shifts are the gravity-gradient and centrifugal axial forces (a_i G_i of Eq. 39 is",
        "±Ω²G ≈ ±1e-6 s⁻² against k = 5.5e-4 s⁻²) and the small coupling with the rigid motion.",
        "The other three boom modes ("
        + ", ".join(f"{m['omega_rad_s']:.4g}" for m in boom_modes if m not in cantilever)
        + " rad/s) are not cantilever modes: in them the booms bend in the",
        "pattern that carries angular momentum and the light hub (J ≈ 8–12 kg·m² against",
        "J_i ≈ 1146 kg·m² per boom) swings against them, so the root is far from clamped. They",
        "set the fastest time scale of the model (period "
        f"{2 * math.pi / max(m['omega_rad_s'] for m in nom['modes']):.1f} s) and the stability "
        "limit of the",
        "fixed-step RK4-Gill runs of check 4.",
        "",
        f"Boom-mode criterion (within 1 %): {verdict(ok_boom)}; damping ratio criterion "
        f"(within 5 % of ζ(1 − Mφ²)): {verdict(ok_zeta)}.",
        "",
    )
    return {"section": sec, "nominal": nom}


# --------------------------------------------------------------------------------------------
# 3. Independent derivation
# --------------------------------------------------------------------------------------------


def check_independent(ctx: Context) -> Section:
    sec = Section("3. Independent derivation", "3-independent-derivation")
    cmd = [sys.executable, "-m", "pytest", "-q", "-s", "-p", "no:cacheprovider", INDEPENDENT_TEST]
    if ctx.quick:
        cmd[4:4] = ["-m", "not slow"]
    w0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - w0
    lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
    final = next(
        (ln for ln in reversed(lines) if re.search(r"\d+ (passed|failed|error)", ln)),
        lines[-1] if lines else "(no output)",
    )
    final = final.strip("= ").strip()
    agree = re.findall(
        r"n=(\d) hub=(\w+): max rel\. diff mass ([\d.e+-]+), forcing ([\d.e+-]+)", proc.stdout
    )
    teeth = re.findall(r"(\w+): rel\. diff mass ([\d.e+-]+), forcing ([\d.e+-]+)", proc.stdout)
    teeth = [t for t in teeth if not t[0].startswith("hub")]
    ok = proc.returncode == 0 and "failed" not in final and "error" not in final
    worst = max((max(float(a[2]), float(a[3])) for a in agree), default=float("nan"))
    sec.rows.append(
        Row(
            "3 independent Kane derivation",
            "pytest passes; [A], {X} agree < 1e-10",
            f"{final}; max rel. diff {worst:.1e}",
            ok,
        )
    )
    shown = " ".join(c if " " not in c else f"'{c}'" for c in cmd[1:])
    sec.add(
        f"`{INDEPENDENT_TEST}` rebuilds the model with `sympy.physics.mechanics.KanesMethod`",
        "from particles, a rigid hub, the tidal gravity force, internal elastic and damping",
        "forces and the radiation forces at the tips, without anything from `derivation/`;",
        "it compares Kane's mass matrix and forcing with the project's [A] and {X} (Eqs. 59–61)",
        "at random states and parameters (radiation and damping included), and checks that",
        "deliberate mistakes in the Kane model are detected. This script runs it in a",
        "subprocess (it never imports SymPy itself):",
        "",
        "```",
        f"python {shown}",
        "```",
        "",
        f"Result line: `{final}` (exit code {proc.returncode}, wall {wall:.1f} s"
        + (", slow cases deselected (--quick)" if ctx.quick else "")
        + ").",
        "",
    )
    if agree:
        sec.add(
            *table(
                ["booms", "hub model", "max rel. diff [A]", "max rel. diff {X}"],
                [[a[0], a[1], a[2], a[3]] for a in agree],
            )
        )
    if teeth:
        sec.add(
            "Deliberate mistakes (each must give a difference > 1e-4):",
            "",
            *table(
                ["mutation", "rel. diff [A]", "rel. diff {X}"], [[t[0], t[1], t[2]] for t in teeth]
            ),
        )
    sec.add(f"Criterion: all tests pass (agreement tolerance 1e-10): {verdict(ok)}.", "")
    if not ok:
        tail = "\n".join(proc.stdout.splitlines()[-30:] + proc.stderr.splitlines()[-10:])
        sec.add("```", tail, "```", "")
    return sec


# --------------------------------------------------------------------------------------------
# 4. Convergence
# --------------------------------------------------------------------------------------------


def convergence_setup(scenario_file: str, horizon_s: float, out_step_s: float):
    """Model, parameters, x0, output grid, shadow switches and ν(t) of a shipped scenario."""
    sc = load_scenario(SCENARIOS / scenario_file)
    res = resolve(sc)
    model = load_model(len(sc["booms"]), "quaternion")
    euler = load_model(len(sc["booms"]), "euler", keys=["dcm", "jac_f_x"])
    x0 = sim.initial_state(res, model, euler)
    t_out = np.arange(0.0, horizon_s + 1e-9, out_step_s)
    # one orbit beyond the horizon: shadow_intervals clips at the end of the span, and a clipped
    # 'exit' at the horizon would wrongly light the last stage of the last step
    intervals = shadow.shadow_intervals(res.geometry, 0.0, horizon_s + res.orbital_period_s)
    switches = [t for a, b in intervals for t in (a, b) if 0.0 < t < horizon_s]
    pvec = res.vector(model.parameters)
    f = model["f"]
    radiation = sc["environment"]["radiation"]

    def nu(t: float) -> float:  # shadow on [enter, exit): a step starting at a switch sees after
        return 0.0 if (not radiation or any(a <= t < b for a, b in intervals)) else 1.0

    def rhs(t, y):
        return np.array(f(y, t, pvec, nu(t))).ravel()

    return sc, res, model, x0, t_out, switches, rhs


def cvodes_solution(sc, model, x0, t_out, rtol, atol):
    s2 = {**sc, "run": {**sc["run"], "rtol": rtol, "atol": atol}}
    r2 = resolve(s2)
    bounds, intervals = sim._segments(r2, float(t_out[-1]))
    w0 = time.perf_counter()
    out = sim.integrate_cvodes(r2, model, x0, t_out, bounds, intervals)
    if not out.finished:
        raise RuntimeError(f"CVODES rtol {rtol}: {out.stopped_reason}")
    return out.x, out.steps, time.perf_counter() - w0


def scaled_error(y: np.ndarray, ref: np.ndarray) -> float:
    """max over outputs and states of |y − ref| / max_t |ref| (each state on its own scale)."""
    scale = np.max(np.abs(ref), axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    return float(np.max(np.abs(y - ref) / scale))


def check_convergence(ctx: Context) -> Section:
    sec = Section("4. Convergence", "4-convergence")
    horizon, out_step = 1200.0, 100.0
    sc, res, model, x0, t_out, switches, rhs = convergence_setup("case2b.toml", horizon, out_step)
    lam_max = max(math.hypot(*z) for z in linearize(sc)["eigenvalues"])
    ref, ref_steps, ref_wall = cvodes_solution(sc, model, x0, t_out, 1e-13, 1e-16)
    check, _, _ = cvodes_solution(sc, model, x0, t_out, 1e-14, 1e-17)
    ref_err = scaled_error(check, ref)

    steps_h = [0.25, 0.5, 1.0, 2.0] if ctx.quick else [0.125, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0]
    fit_h = [h for h in steps_h if h <= 2.0]
    rk = []
    for h in steps_h:
        w0 = time.perf_counter()
        out = rk4gill.integrate(rhs, t_out, x0, h0=h, adaptive=False, breakpoints=switches)
        if not out.finished:
            raise RuntimeError(f"RK4-Gill h = {h}: {out.message}")
        rk.append(
            (h, scaled_error(out.y, ref), out.steps, out.rhs_evaluations, time.perf_counter() - w0)
        )
    hh = np.array([r[0] for r in rk if r[0] in fit_h])
    ee = np.array([r[1] for r in rk if r[0] in fit_h])
    slope, icpt = np.polyfit(np.log(hh), np.log(ee), 1)
    ok_rk = abs(slope - 4.0) <= 0.3

    rtols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11]
    cv = []
    for rt in rtols:
        y, nst, wall = cvodes_solution(sc, model, x0, t_out, rt, rt * 1e-3)
        cv.append((rt, scaled_error(y, ref), nst, wall))
    errs = [c[1] for c in cv]
    monotone = all(b < a for a, b in zip(errs[:-1], errs[1:], strict=True))
    cv_slope = np.polyfit(np.log(rtols), np.log(errs), 1)[0]

    fig = Figure(figsize=(9.5, 4.0))
    a1, a2 = fig.subplots(1, 2)
    h_all = np.array([r[0] for r in rk])
    e_all = np.array([r[1] for r in rk])
    a1.loglog(h_all, e_all, "o-", label="RK4-Gill, fixed step")
    a1.loglog(hh, np.exp(icpt) * hh**slope, "k--", lw=0.8, label=f"fit: slope {slope:.2f}")
    a1.axhline(ref_err, color="0.5", ls=":", lw=0.8, label="reference error (est.)")
    a1.set_xticks(h_all, [fmt(h) for h in h_all])
    a1.xaxis.set_minor_formatter(NullFormatter())
    a1.set_xlabel("step h (s)")
    a1.set_ylabel("scaled max error")
    a1.set_title("RK4-Gill against CVODES rtol 1e-13")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3, which="both")
    a2.loglog(rtols, errs, "s-", color="C1", label="CVODES (Adams)")
    a2.loglog(rtols, rtols, color="0.5", ls=":", lw=0.8, label="error = rtol")
    a2.invert_xaxis()
    a2.set_xlabel("rtol (atol = 1e-3 rtol)")
    a2.set_ylabel("scaled max error")
    a2.set_title("CVODES against rtol 1e-13")
    a2.legend(fontsize=8)
    a2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_convergence.png", dpi=DPI)

    sec.rows += [
        Row("4a RK4-Gill order", "log-log slope 4 ± 0.3", f"{slope:.3f}", ok_rk),
        Row(
            "4b CVODES convergence",
            "error decreases monotonically, rtol 1e-6 → 1e-11",
            f"{errs[0]:.1e} → {errs[-1]:.1e}",
            monotone,
        ),
    ]
    shadow_txt = (
        f"the shadow exit at t = {switches[0]:.1f} s is a breakpoint" if switches else "no switch"
    )
    sec.add(
        f"Case 2B as shipped (radiation, shadow, damping, axial force on), from t = 0 to "
        f"{horizon:.0f} s ({horizon / res.orbital_period_s:.3f} orbit; {shadow_txt}), outputs",
        f"every {out_step:.0f} s. The right-hand side is the generated model's `f`",
        '(`load_model(3, "quaternion")["f"]`) with the parameter vector of',
        "`resolve(scenario)` and ν = 0 on the shadow intervals [enter, exit), 1 elsewhere.",
        "RK4-Gill runs through `lzeebe.runtime.rk4gill.integrate(..., adaptive=False,",
        "breakpoints=switches)`; CVODES through `simulate.integrate_cvodes` (the `simulate`",
        "path, Adams). The error is max over the outputs and the 19 states of",
        "|y − y_ref| / max_t |y_ref| (each state on its own scale). Reference: CVODES at",
        f"rtol 1e-13, atol 1e-16 ({ref_steps} steps); it differs from an rtol 1e-14 run by "
        f"{ref_err:.1e}.",
        "",
        "RK4-Gill, fixed step:",
        "",
        *table(
            ["h (s)", "error", "ratio to next smaller h", "steps", "f evaluations", "wall (s)"],
            [
                [
                    fmt(h),
                    f"{e:.3e}",
                    (f"{e / rk[i - 1][1]:.2f}" if i else "—"),
                    str(n),
                    str(nf),
                    f"{w:.2f}",
                ]
                for i, (h, e, n, nf, w) in enumerate(rk)
            ],
        ),
        f"Fit of log(error) against log(h) over h = {', '.join(fmt(h) for h in fit_h)} s "
        f"(numpy.polyfit): slope **{slope:.3f}** (a ratio of 16 per halving is fourth order).",
        f"Criterion 4 ± 0.3: {verdict(ok_rk)}."
        + (
            f" At h = 4 and 8 s the step is no longer small against the "
            f"{2 * math.pi / lam_max:.1f} s period of the hub–boom modes (abs(λ)h = "
            f"{4 * lam_max:.2f} and {8 * lam_max:.2f}, with abs(λ)max = {lam_max:.4f} rad/s from "
            "the linearization; RK4 is unstable beyond abs(λ)h ≈ 2.8), so those points are "
            "outside the asymptotic range and not fitted."
            if not ctx.quick
            else ""
        ),
        "",
        "CVODES as the tolerance tightens:",
        "",
        *table(
            ["rtol", "atol", "error", "steps", "wall (s)"],
            [
                [f"{rt:.0e}", f"{rt * 1e-3:.0e}", f"{e:.3e}", str(n), f"{w:.3f}"]
                for rt, e, n, w in cv
            ],
        ),
        f"Monotone decrease: {verdict(monotone)}; the error falls as rtol^{cv_slope:.2f}.",
        "The scaled error sits above rtol because it divides absolute errors of small",
        "components (ω_x, ω_y, p_k ≈ 1e-4) by their own scale, while CVODES weighs every",
        "component by rtol |y| + atol, and the global error accumulates over ≈ 1000 steps.",
        "",
        "The fast part of this check (slope over h = 0.25, 0.5, 1 s on a 300 s horizon; monotone",
        "CVODES errors) is `tests/runtime/test_convergence.py`.",
        "",
        f"![Convergence]({ctx.img_rel('validation_convergence.png')})",
        "",
    )
    return sec


# --------------------------------------------------------------------------------------------
# 5. The report's cases
# --------------------------------------------------------------------------------------------

TOLS = [("rtol 1e-9", []), ("rtol 1e-11", ["run.rtol=1e-11", "run.atol=1e-14"])]
TILT_LIMIT_DEG = 20.0


def capture_stats(run: Run) -> dict:
    """Capture: the spacecraft plane within 20° of the orbit plane from some t_c on, for at
    least the last two orbits (pitch θ3 is free: neutral for three equal booms, §9)."""
    tilt = tilt_deg(run)
    out = np.nonzero(tilt >= TILT_LIMIT_DEG)[0]
    t = run.t
    last_out = float(t[out[-1]]) if out.size else 0.0
    captured = (not out.size) or (last_out <= t[-1] - 2 * run.period_s)
    return {
        "tilt": tilt,
        "frac_inside": float(np.mean(tilt < TILT_LIMIT_DEG)),
        "last_out_orbits": last_out / run.period_s,
        "captured": bool(captured),
        "max_tilt": float(tilt.max()),
    }


def case1_stats(run: Run) -> dict:
    t, th3 = run.t, run.theta(3)
    a0, b0 = run.intervals[0]
    m = (t >= max(a0, 0.0)) & (t <= b0)
    rate = float(np.polyfit(t[m], th3[m], 1)[0])
    wn = np.sqrt(
        run.cols["omega_x_rad_s"] ** 2
        + run.cols["omega_y_rad_s"] ** 2
        + run.cols["omega_z_rad_s"] ** 2
    )
    next_in = run.intervals[1][0] if len(run.intervals) > 1 else t[-1]
    sun = (t > b0) & (t <= next_in)
    big = np.nonzero(np.abs(th3) >= 2 * math.pi)[0]
    return {
        "rate": rate,
        "rate_ratio": rate / -run.omega,
        "shadow_exit": b0,
        "w_shadow": float(wn[m].max()),
        "w_sun": float(wn[sun].max()),
        "w_max": float(wn.max()),
        "t_2pi_orbits": float(t[big[0]] / run.period_s) if big.size else float("nan"),
        "sign_2pi": (int(np.sign(th3[big[0]])) if big.size else 0),
        "tip_max": float(np.max(np.abs(run.tips()))),
        **capture_stats(run),
    }


def divergence_time(a: Run, b: Run, limit: float = 0.1) -> float:
    n = min(len(a.t), len(b.t))
    d = np.max(
        np.abs(np.column_stack([a.theta(k)[:n] - b.theta(k)[:n] for k in (1, 2, 3)])), axis=1
    )
    k = np.nonzero(d > limit)[0]
    return float(a.t[k[0]] / a.period_s) if k.size else float("nan")


def case1(ctx: Context, orbits: float, sec: Section, nominal_lin: dict) -> None:
    runs = [
        run_case(ctx, "case1.toml", ov + [f"run.orbits={orbits}"], f"case1_{i}")
        for i, (_, ov) in enumerate(TOLS)
    ]
    st = [case1_stats(r) for r in runs]
    t_div = divergence_time(*runs)
    pitch_mode = max(_entries(nominal_lin), key=lambda m: m["shares"]["pitch"])
    pitch_orbits = 2 * math.pi / pitch_mode["w"] / runs[0].period_s
    omega = runs[0].omega

    fig = Figure(figsize=(9.5, 6.5))
    axs = fig.subplots(2, 2, sharex=True).ravel()
    for k in range(3):
        for r, (lab, _), ls in zip(runs, TOLS, ("-", "--"), strict=True):
            axs[k].plot(r.orbits, r.theta(k + 1), ls, lw=0.9, label=lab)
        axs[k].set_ylabel(f"θ{k + 1} (rad)")
    axs[2].axhline(2 * math.pi, color="k", lw=0.5, ls=":")
    axs[2].axhline(-2 * math.pi, color="k", lw=0.5, ls=":")
    for s, (lab, _), ls in zip(st, TOLS, ("-", "--"), strict=True):
        axs[3].plot(runs[0].orbits[: len(s["tilt"])], s["tilt"], ls, lw=0.8, label=lab)
    axs[3].axhline(TILT_LIMIT_DEG, color="r", lw=0.8, ls=":", label="20° capture cone")
    axs[3].set_ylabel("tilt of the plane (°)")
    for ax in axs:
        shade(ax, runs[0])
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[3].legend(fontsize=8)
    axs[2].set_xlabel("time (orbits); grey: shadow")
    axs[3].set_xlabel("time (orbits)")
    fig.suptitle("Case 1 on the nominal spacecraft, two tolerances")
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_case1.png", dpi=DPI)

    ok_rate = all(abs(s["rate_ratio"] - 1) < 0.02 for s in st)
    ok_spin = all(s["w_sun"] > 10 * s["w_shadow"] for s in st)
    ok_2pi = all(np.isfinite(s["t_2pi_orbits"]) for s in st)
    ok_tip = all(s["tip_max"] < 1.0 for s in st)
    ok_cap = all(not s["captured"] for s in st)
    both = " / ".join
    sec.rows += [
        Row(
            "5.1a Case 1: θ3 rate in the first shadow",
            "−Ω within 2 % (both tolerances)",
            both(f"{s['rate_ratio']:.4f} Ω" for s in st).replace("Ω", "(−Ω)"),
            ok_rate,
        ),
        Row(
            "5.1b Case 1: radiation spins it up after the shadow",
            "max abs(ω) in first sunlit arc > 10 × in first shadow",
            both(f"{s['w_sun'] / s['w_shadow']:.0f}×" for s in st),
            ok_spin,
        ),
        Row(
            "5.1c Case 1: θ3 passes 2π",
            "abs(θ3) reaches 2π",
            both(f"at {s['t_2pi_orbits']:.3f} orbits" for s in st),
            ok_2pi,
        ),
        Row(
            "5.1d Case 1: tip deflections",
            "< 1 m",
            both(f"{s['tip_max']:.3f} m" for s in st),
            ok_tip,
        ),
        Row(
            f"5.1e Case 1: no capture in {orbits:g} orbits",
            "not captured (20° criterion)",
            both(f"in cone {s['frac_inside'] * 100:.0f} % of time" for s in st),
            ok_cap,
        ),
    ]
    sec.add(
        "### Case 1",
        "",
        "Report (§8): *θ3 first grows in magnitude at the orbital rate; after leaving the",
        "shadow the radiation torques spin the spacecraft; tip deflections stay well below 1 m",
        "while the angles grow large, θ3 passes 2π; over about 20 orbits no sign of capture in",
        "the planar gravity-gradient equilibrium.*",
        "",
        "```",
        *[r.command for r in runs],
        "```",
        "",
        "Capture criterion: the spacecraft plane (body z axis against ± the orbit normal, tilt",
        "= arccos|cos θ1 cos θ2|) stays within 20° of the orbit plane from some instant on, for",
        "at least the last two orbits of the run. θ3 is not part of it: for three equal booms",
        "pitch is neutral (§9; check 2: the flexible pitch period is "
        f"{pitch_orbits:.0f} orbits), so any θ3 is",
        "part of the planar equilibrium family.",
        "",
        *table(
            ["quantity", *[lab for lab, _ in TOLS], "report"],
            [
                [
                    f"θ3 rate over the first shadow (0 → {st[0]['shadow_exit']:.0f} s)",
                    *[f"{s['rate']:.6e} rad/s = {s['rate_ratio']:.5f} × (−Ω)" for s in st],
                    "grows at the orbital rate",
                ],
                [
                    "max abs(ω) (inertial): first shadow / first sunlit arc / whole run (rad/s)",
                    *[f"{s['w_shadow']:.2e} / {s['w_sun']:.2e} / {s['w_max']:.2e}" for s in st],
                    "radiation spins it after the shadow",
                ],
                [
                    "first time abs(θ3) ≥ 2π (orbits), sign",
                    *[f"{s['t_2pi_orbits']:.3f}, {'+' if s['sign_2pi'] > 0 else '−'}" for s in st],
                    "θ3 passes 2π",
                ],
                ["max tip deflection (m)", *[f"{s['tip_max']:.3f}" for s in st], "well below 1 m"],
                [
                    "max tilt (°); share of time inside 20°",
                    *[f"{s['max_tilt']:.1f}; {s['frac_inside'] * 100:.0f} %" for s in st],
                    "—",
                ],
                [
                    "last exit from the 20° cone (orbits); captured?",
                    *[
                        f"{s['last_out_orbits']:.2f}; {'yes' if s['captured'] else 'no'}"
                        for s in st
                    ],
                    "no capture",
                ],
            ],
        ),
        f"Ω = {omega:.7g} rad/s. The spacecraft starts with zero inertial angular velocity, so",
        "relative to the rotating orbital axes it turns at −Ω about the orbit normal: θ3",
        "falls at the orbital rate while the shadow hides the radiation (gravity gradient",
        "gives no pitch torque for Ix = Iy). In sunlight the unequal balloon reflectivities",
        "make a radiation torque that spins the body up and tilts it out of the orbit plane.",
        "At the rate −Ω, abs(θ3) would reach 2π after exactly one orbit; the measured",
        f"{st[0]['t_2pi_orbits']:.3f} orbits says the spin-up in the first sunlit arc slows the",
        "relative rotation only slightly at first.",
        "",
        "Sensitivity: after the spin-up the motion is a tumble with large angles, and the two",
        f"tolerances part (max abs(Δθ) > 0.1 rad) after {t_div:.2f} orbits. Beyond that point",
        "the details (when θ3 turns back, the final angles, the exact share of time in the",
        "cone) are set by the integration error, amplified by the tumble and by the on/off",
        "switching of the radiation at each shadow crossing; any integrator, the report's",
        "included, would show other details. The qualitative statements above hold for both",
        "tolerances.",
        "",
        f"![Case 1]({ctx.img_rel('validation_case1.png')})",
        "",
    )


def amplitude(y: np.ndarray) -> tuple[float, float]:
    """(mean, half peak-to-peak)."""
    return float(np.mean(y)), float(0.5 * (np.max(y) - np.min(y)))


def case2a(ctx: Context, orbits: float, sec: Section, nominal_lin: dict) -> None:
    runs = [
        run_case(ctx, "case2a.toml", ov + [f"run.orbits={orbits}"], f"case2a_{i}")
        for i, (_, ov) in enumerate(TOLS)
    ]
    r = runs[0]
    first = r.t <= r.period_s
    last = r.t >= r.t[-1] - r.period_s
    tips = {f"{x}{i}": r.cols[f"tip_{x}{i}_m"] for i in (1, 2, 3) for x in "vw"}
    amp_first = {k: amplitude(v[first]) for k, v in tips.items()}
    amp_last = {k: amplitude(v[last]) for k, v in tips.items()}
    caps = [capture_stats(x) for x in runs]
    th_max = [[float(np.max(np.abs(x.theta(k)))) for k in (1, 2, 3)] for x in runs]
    eq_v = nominal_lin["equilibrium"]["tip_deflection_m"][0::2]
    res = resolve(r.scenario)
    i_c = (
        r.scenario["environment"]["solar_flux_W_m2"]
        / r.scenario["environment"]["speed_of_light_m_s"]
    )
    w_static = []
    for b, m in zip(r.scenario["booms"], res.modes, strict=True):
        force = i_c * math.pi * b["balloon_radius_m"] ** 2 * (1 + 4 / 9 * b["diffuse_reflection"])
        w_static.append(m.phi_tip**2 * force / m.k)
    a23 = [amp_first["v2"][1], amp_first["v3"][1]]
    zeta_eff = [
        b["damping_ratio"] * m.tip_ratio
        for b, m in zip(r.scenario["booms"], res.modes, strict=True)
    ]
    efold = 1.0 / (zeta_eff[0] * res.modes[0].omega_rad_s) / r.period_s
    stiffer = math.sqrt(0.5 * (a23[0] + a23[1]) / 0.04)
    ok_amp = all(0.02 <= a <= 0.08 for a in a23)
    ok_eq = all(c["max_tilt"] < TILT_LIMIT_DEG for c in caps)
    diff_tip = max(float(np.max(np.abs(runs[0].tips() - runs[1].tips()[: len(runs[0].t)]))), 0.0)

    fig = Figure(figsize=(9.5, 6.5))
    axs = fig.subplots(2, 2).ravel()
    axs[0].plot(r.orbits, np.degrees(r.theta(1)), lw=0.8, label="θ1")
    axs[0].plot(r.orbits, np.degrees(r.theta(2)), lw=0.8, label="θ2")
    axs[0].plot(r.orbits, caps[0]["tilt"], "k:", lw=0.8, label="tilt")
    axs[0].set_ylabel("angle (°)")
    axs[0].set_xlabel("time (orbits)")
    axs[0].legend(fontsize=8)
    axs[1].plot(r.orbits, r.theta(3), lw=0.8, color="C3")
    axs[1].set_ylabel("θ3 (rad)")
    axs[1].set_xlabel("time (orbits)")
    t1 = r.t[first]
    for k, c in (("v2", "C1"), ("v3", "C2")):
        axs[2].plot(t1, tips[k][first], lw=0.8, color=c, label=f"tip {k}")
        axs[2].axhline(eq_v[int(k[1]) - 1], color=c, lw=0.8, ls="--")
    axs[2].set_ylabel("in-plane tip deflection (m)")
    axs[2].set_xlabel("time (s), first orbit; dashed: static deflection (check 2)")
    axs[2].legend(fontsize=8)
    for k, c in (("w1", "C0"), ("w2", "C1"), ("w3", "C2")):
        axs[3].plot(t1, tips[k][first], lw=0.8, color=c, label=f"tip {k}")
    axs[3].set_ylabel("out-of-plane tip deflection (m)")
    axs[3].set_xlabel("time (s), first orbit")
    axs[3].legend(fontsize=8)
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle("Case 2A on the nominal spacecraft (rtol 1e-9)")
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_case2a.png", dpi=DPI)

    sec.rows += [
        Row(
            "5.2a Case 2A: tip oscillation, booms 2 and 3",
            "of the order of 0.04 m (0.02–0.08 m)",
            f"v2 ±{a23[0]:.3f} m, v3 ±{a23[1]:.3f} m (1st orbit)",
            ok_amp,
        ),
        Row(
            "5.2b Case 2A: equilibrium kept",
            "tilt < 20° throughout (both tolerances)",
            " / ".join(f"max tilt {c['max_tilt']:.1f}°" for c in caps),
            ok_eq,
        ),
    ]
    sec.add(
        "### Case 2A",
        "",
        "Report (§8): *the Sun is normal to the orbit plane; booms 2 and 3 oscillate about the",
        "deformed equilibrium with tip amplitude of the order of 0.04 m; small θ1, θ2",
        "oscillations; the gravity-gradient equilibrium is kept.*",
        "",
        "```",
        *[x.command for x in runs],
        "```",
        "",
        "Tip deflections, mean and half peak-to-peak amplitude (rtol 1e-9; the rtol 1e-11 run",
        f"differs by at most {diff_tip:.1e} m):",
        "",
        *table(
            [
                "tip",
                "first orbit: mean (m)",
                "first orbit: amplitude (m)",
                "last orbit: mean (m)",
                "last orbit: amplitude (m)",
                "static estimate (m)",
            ],
            [
                [
                    k,
                    f"{amp_first[k][0]:+.4f}",
                    f"{amp_first[k][1]:.4f}",
                    f"{amp_last[k][0]:+.4f}",
                    f"{amp_last[k][1]:.4f}",
                    (
                        f"{eq_v[int(k[1]) - 1]:+.4f} (gravity gradient)"
                        if k[0] == "v"
                        else f"{np.mean(w_static):+.4f} (radiation, collective)"
                    ),
                ]
                for k in tips
            ],
        ),
        *table(
            ["", *[lab for lab, _ in TOLS]],
            [
                [
                    "max abs(θ1), abs(θ2) (°)",
                    *[f"{math.degrees(m[0]):.2f}, {math.degrees(m[1]):.2f}" for m in th_max],
                ],
                [
                    "θ3 range (rad)",
                    *[f"{x.theta(3).min():+.3f} … {x.theta(3).max():+.3f}" for x in runs],
                ],
                ["max tilt of the plane (°)", *[f"{c['max_tilt']:.2f}" for c in caps]],
            ],
        ),
        "Reading: the booms start straight (q = 0), so each one oscillates about its static",
        "deflection with an amplitude equal to that deflection, then decays with the modal",
        f"damping ratio ζ(1 − Mφ²) = {zeta_eff[0]:.5f} (e-folding time {efold:.1f} orbits). "
        "In-plane, only booms",
        "2 and 3 have a static deflection (gravity gradient; boom 1 lies along the local",
        "vertical): that is the report's oscillation of booms 2 and 3, here "
        f"±{a23[0]:.3f} m about {amp_first['v2'][0]:+.3f} m",
        f"and ±{a23[1]:.3f} m about {amp_first['v3'][0]:+.3f} m. The static deflection scales",
        "as Ω²/ω_i² (gravity-gradient load against bending stiffness): the report's boom data",
        "are not in the scan, and the project's nominal booms (parameters.md) give "
        f"{abs(eq_v[1]):.3f} m",
        f"instead of ≈ 0.04 m (booms {stiffer:.2f} times higher in frequency would give 0.04 m;",
        "not tuned here). Out of plane, the radiation pressure (Sun along the orbit normal)",
        "bends all three booms by the same amount, the mean of φ(ℓ)² F_i / k_i over the booms",
        f"({np.mean(w_static):.4f} m; per boom {min(w_static):.4f}–{max(w_static):.4f} m if "
        "each were a",
        "clamped cantilever), and they oscillate about it with the same amplitude: the",
        "differences between the balloons' forces tilt the light hub instead of bending the",
        "booms differently (that pattern is the stiff hub–boom modes of check 2).",
        "",
        "The differential radiation torque of the three balloons (c_rd = 0.1, 0.5, 0.9)",
        "is constant in the orbital axes here and is balanced by the gravity-gradient",
        f"stiffness at a tilt of a few degrees (max {caps[0]['max_tilt']:.1f}°): the",
        "equilibrium is kept, with θ1 (yaw, the softer of the two out-of-plane axes, rigid",
        "frequency Ω) offset more than θ2 (roll, 2Ω). θ3 wanders because pitch is almost",
        "neutral for equal booms (check 2) and the tilted plane sees an in-plane radiation",
        "force component.",
        "",
        f"![Case 2A]({ctx.img_rel('validation_case2a.png')})",
        "",
    )


def case2b_stats(run: Run, early_orbits: float = 3.0) -> dict:
    t = run.t
    early = t <= early_orbits * run.period_s
    th1, th2 = run.theta(1), run.theta(2)
    p2, n2 = zero_crossing_period(t[early], th2[early])
    p1, n1 = zero_crossing_period(t, th1)
    wz = run.cols["omega_z_rad_s"]
    slope, icpt = np.polyfit(t, wz, 1)
    return {
        "th2_max": float(np.degrees(th2.max())),
        "th2_min": float(np.degrees(th2.min())),
        "th2_early_max": float(np.degrees(th2[early].max())),
        "th2_early_min": float(np.degrees(th2[early].min())),
        "p2": p2,
        "p2_fft": fft_peak_period(t, th2),
        "th1_early": float(np.degrees(np.max(np.abs(th1[early])))),
        "th1_max": float(np.degrees(np.max(np.abs(th1)))),
        "p1": p1,
        "p1_fft": fft_peak_period(t, th1),
        "wz_slope": float(slope),
        "wz_icpt": float(icpt),
        "wz_change": float(slope * t[-1]),
        "wz_range": (float(wz.min()), float(wz.max())),
        "th3_end": float(run.theta(3)[-1]),
        "th1_per_orbit": [
            float(
                np.degrees(
                    np.max(np.abs(th1[(t >= k * run.period_s) & (t <= (k + 1) * run.period_s)]))
                )
            )
            for k in range(int(round(t[-1] / run.period_s)))
        ],
    }


def case2b(ctx: Context, orbits: float, sec: Section, nominal_lin: dict) -> None:
    runs = [
        run_case(ctx, "case2b.toml", ov + [f"run.orbits={orbits}"], f"case2b_{i}")
        for i, (_, ov) in enumerate(TOLS)
    ]
    diag_ov = ["environment.radiation=false", f"run.orbits={orbits}"]
    diag = run_case(ctx, "case2b.toml", diag_ov, "case2b_noradiation")
    st = [case2b_stats(x) for x in runs]
    sd = case2b_stats(diag)
    r = runs[0]
    omega = r.omega
    oop = sorted(_most(nominal_lin, "yaw_roll", 2), key=lambda m: m["w"])
    lin_p = [2 * math.pi / m["w"] for m in oop]

    fig = Figure(figsize=(9.5, 7.0))
    axs = fig.subplots(2, 2).ravel()
    early = r.t <= 4 * r.period_s
    for k, c in ((2, "C0"), (1, "C1")):
        axs[0].plot(r.orbits[early], np.degrees(r.theta(k)[early]), lw=0.9, color=c, label=f"θ{k}")
        axs[1].plot(r.orbits, np.degrees(r.theta(k)), lw=0.6, color=c, label=f"θ{k}")
    axs[0].plot(
        diag.orbits[diag.t <= 4 * r.period_s],
        np.degrees(diag.theta(1)[diag.t <= 4 * r.period_s]),
        lw=0.8,
        ls="--",
        color="C3",
        label="θ1, radiation off",
    )
    axs[0].set_title("first 4 orbits")
    axs[1].set_title(f"{orbits:g} orbits")
    for ax in axs[:2]:
        shade(ax, r)
    axs[0].set_xlim(0, 4)
    axs[1].set_xlim(0, orbits)
    for ax in axs[:2]:
        ax.set_ylabel("angle (°)")
        ax.set_xlabel("time (orbits); grey: shadow")
        ax.legend(fontsize=8)
    wz = r.cols["omega_z_rad_s"]
    axs[2].plot(r.orbits, wz * 1e3, lw=0.5, label="ω_z")
    axs[2].plot(
        r.orbits,
        (st[0]["wz_icpt"] + st[0]["wz_slope"] * r.t) * 1e3,
        "k--",
        lw=1.0,
        label=f"fit: {st[0]['wz_slope']:.2e} rad/s²",
    )
    axs[2].axhline(omega * 1e3, color="r", lw=0.6, ls=":", label="Ω")
    axs[2].set_ylabel("ω_z (1e-3 rad/s)")
    axs[2].set_xlabel("time (orbits)")
    axs[2].legend(fontsize=8)
    for k, c in ((2, "C0"), (1, "C1")):
        y = r.theta(k) - r.theta(k).mean()
        n = 16 * len(y)
        spec = np.abs(np.fft.rfft(y * np.hanning(len(y)), n))
        fr = np.fft.rfftfreq(n, r.t[1] - r.t[0]) / (omega / (2 * math.pi))
        keep = fr <= 4
        axs[3].semilogy(fr[keep], spec[keep] / spec.max(), lw=0.8, color=c, label=f"θ{k}")
    for m in oop:
        axs[3].axvline(m["w"] / omega, color="k", lw=0.6, ls=":")
    axs[3].set_xlabel("frequency / Ω (dotted: linearized out-of-plane modes)")
    axs[3].set_ylabel("spectrum (rel.)")
    axs[3].set_ylim(1e-5, 2)
    axs[3].legend(fontsize=8)
    for ax in axs:
        ax.grid(alpha=0.3)
    fig.suptitle("Case 2B on the nominal spacecraft (rtol 1e-9)")
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_case2b.png", dpi=DPI)

    ok_ext = all(
        4.5 <= s["th2_early_max"] <= 5.5 and -5.5 <= s["th2_early_min"] <= -4.5 for s in st
    )
    ok_per = all(abs(s["p2"] - 3000.0) / 3000.0 < 0.1 for s in st)
    ok_x = all(
        abs(s["p1_fft"] - 2 * s["p2"]) / (2 * s["p2"]) < 0.1
        and 0.5 <= s["th1_max"] / max(abs(s["th2_max"]), abs(s["th2_min"])) <= 2.0
        for s in st
    )
    diag_ratio = sd["th1_max"] / max(abs(sd["th2_max"]), abs(sd["th2_min"]))
    ok_gyro = diag_ratio >= 0.5
    ok_wz = all(s["wz_slope"] < 0 for s in st)
    sec.rows += [
        Row(
            "5.3a Case 2B: θ2 between ±5°",
            "extremes 5° ± 0.5° (first 3 orbits)",
            " / ".join(f"{s['th2_early_min']:+.2f}° … {s['th2_early_max']:+.2f}°" for s in st),
            ok_ext,
        ),
        Row(
            "5.3b Case 2B: θ2 period",
            "3,000 s ± 10 %",
            " / ".join(f"{s['p2']:.0f} s" for s in st),
            ok_per,
        ),
        Row(
            "5.3c Case 2B: θ1 oscillation, same amplitude, twice the period",
            "θ1 spectral peak at 2 × θ2's period ± 10 %; max abs(θ1) 0.5–2 × max abs(θ2)",
            " / ".join(f"{s['p1_fft']:.0f} s, {s['th1_max']:.1f}°" for s in st),
            ok_x,
        ),
        Row(
            "5.3d Case 2B: … driven by gyroscopic coupling",
            "radiation off: max abs(θ1) ≥ 0.5 × max abs(θ2)",
            f"{sd['th1_max']:.3f}° ({diag_ratio:.3f} ×)",
            ok_gyro,
        ),
        Row(
            "5.3e Case 2B: secular decrease of ω_z",
            "fitted slope < 0",
            " / ".join(f"{s['wz_slope']:+.2e} rad/s²" for s in st),
            ok_wz,
        ),
    ]
    ix, iy, iz = inertia_from_scenario(r.scenario)
    coupling = ix + iy - iz
    per_orbit = ", ".join(f"{v:.1f}" for v in st[0]["th1_per_orbit"])
    pitch_mode = max(_entries(nominal_lin), key=lambda m: m["shares"]["pitch"])
    pitch_orbits = 2 * math.pi / pitch_mode["w"] / r.period_s
    sec.add(
        "### Case 2B",
        "",
        "Report (§8): *the spacecraft oscillates between θ2 = ±5° with a period of about",
        "3,000 s; a gyroscopic coupling drives an oscillation about x of the same amplitude",
        "and twice the period; a small secular decrease of ω_z.*",
        "",
        "```",
        *[x.command for x in runs],
        diag.command + "    # diagnostic",
        "```",
        "",
        *table(
            ["quantity", *[lab for lab, _ in TOLS], "radiation off (diagnostic)", "report"],
            [
                [
                    "θ2 extremes, first 3 orbits (°)",
                    *[f"{s['th2_early_min']:+.3f} … {s['th2_early_max']:+.3f}" for s in st + [sd]],
                    "±5",
                ],
                [
                    f"θ2 extremes, {orbits:g} orbits (°)",
                    *[f"{s['th2_min']:+.3f} … {s['th2_max']:+.3f}" for s in st + [sd]],
                    "±5",
                ],
                [
                    "θ2 period: zero crossings (first 3 orbits) / FFT peak (s)",
                    *[f"{s['p2']:.1f} / {s['p2_fft']:.0f}" for s in st + [sd]],
                    "≈ 3,000",
                ],
                [
                    "max abs(θ1), first 3 orbits (°)",
                    *[f"{s['th1_early']:.3f}" for s in st + [sd]],
                    "5 (same as θ2)",
                ],
                [
                    f"max abs(θ1), {orbits:g} orbits (°)",
                    *[f"{s['th1_max']:.3f}" for s in st + [sd]],
                    "—",
                ],
                [
                    "θ1 period: zero crossings / FFT peak (s)",
                    *[f"{s['p1']:.0f} / {s['p1_fft']:.0f}" for s in st + [sd]],
                    "≈ 6,000",
                ],
                [
                    "ω_z: fitted slope (rad/s²)",
                    *[f"{s['wz_slope']:.3e}" for s in st + [sd]],
                    "small decrease",
                ],
                [
                    "ω_z: change over the run (fit), relative to Ω",
                    *[
                        f"{s['wz_change']:.2e} rad/s ({s['wz_change'] / omega * 100:+.2f} %)"
                        for s in st + [sd]
                    ],
                    "—",
                ],
                ["θ3 at the end (rad)", *[f"{s['th3_end']:+.3f}" for s in st + [sd]], "—"],
            ],
        ),
        "Linear theory (check 2, nominal spacecraft): the out-of-plane modes have periods "
        f"{lin_p[0]:.0f} s (ω = {oop[0]['w'] / omega:.4f} Ω, almost pure θ1, yaw about the local",
        f"vertical x) and {lin_p[1]:.0f} s (ω = {oop[1]['w'] / omega:.4f} Ω, almost pure θ2, roll",
        "about the velocity y). Starting at θ2 = 5° at rest in the orbital axes excites the",
        "2Ω roll mode: θ2 swings between ±5° with the half-orbit period ≈ 3,000 s, exactly as",
        "the report says (the sheet's note: 3,000 s is half of the 5,989 s orbit).",
        "",
        "**θ1, the oscillation about x.** Twice the period of the roll is the Ω yaw mode. In",
        "linear theory (Hughes' roll–yaw equations in these axes) roll and yaw couple only",
        "through the gyroscopic term Ω(Ix + Iy − Iz); for the nominal spacecraft",
        f"Ix + Iy − Iz = {coupling:.2f} kg·m² against Ix = {ix:.2f} kg·m²: the body is nearly",
        "planar (only the hub breaks Iz = Ix + Iy), the coupling is "
        f"{abs(coupling) / ix * 100:.2f} % and the forced yaw",
        "response to a 5° roll at 2Ω, 2 abs(Ix + Iy − Iz) · 5° / (4Ix − (Iz − Iy)), is",
        f"{2 * abs(coupling) * 5 / (4 * ix - (iz - iy)):.4f}°. The",
        f"radiation-off diagnostic agrees: max abs(θ1) = {sd['th1_max']:.3f}° (the rest is",
        "nonlinear and flexible coupling). So the gyroscopic coupling does not drive a 5° yaw",
        "in this model (row 5.3d: **FAIL** against the report's words).",
        "",
        "With radiation on (the shipped case), a θ1 oscillation with twice the period of θ2",
        "and an amplitude of the same order does appear (row 5.3c), but it is driven by the",
        "radiation torque of the unequal balloons: the torque switches on and off with the",
        "shadow once per orbit and the Sun turns once per orbit in the Earth-pointing body",
        "axes, so the forcing repeats at the orbital rate, next to the yaw mode's frequency",
        f"({oop[0]['w'] / omega:.4f} Ω): the yaw amplitude grows orbit by orbit like a resonance,",
        "then beats down and up again. max abs(θ1) per orbit (°):",
        f"{per_orbit}. Its spectral peak is at Ω (period "
        f"{st[0]['p1_fft']:.0f} s), next to the linearized yaw mode. The",
        "report may have seen this, attributed to gyroscopic coupling; a yaw of 5° from",
        "the coupling alone would need a strongly non-planar body (abs(Ix + Iy − Iz)",
        "comparable to Ix), i.e. a much heavier hub than parameters.md's. The report's",
        "parameter table is not in the scan; the model is not tuned to agree.",
        "",
        "**ω_z.** For Ix = Iy the gravity gradient gives no torque about z, so ω_z (the",
        "inertial rate about body z, Ω cos θ1 cos θ2 at rest in the orbital axes) changes",
        "only in sunlight, by the radiation pitch torque (the flat stretches in the plot are",
        f"the shadow). It swings between {st[0]['wz_range'][0]:.4e} and "
        f"{st[0]['wz_range'][1]:.4e} rad/s (±"
        f"{(st[0]['wz_range'][1] - st[0]['wz_range'][0]) / 2 / omega * 100:.0f} % of Ω) over a few",
        "orbits, and the straight-line fit over the run has slope "
        f"{st[0]['wz_slope']:+.2e} rad/s², i.e. "
        f"{st[0]['wz_change'] / omega * 100:+.2f} % of Ω",
        "over the run: no secular decrease (row 5.3e: **FAIL** against the report). Without",
        "radiation ω_z rises smoothly by "
        f"{sd['wz_change'] / omega * 100:+.2f} % of Ω: θ3 drifts (to {sd['th3_end']:+.3f} rad)",
        "and the weak flexible pitch stiffness (pitch period "
        f"≈ {pitch_orbits:.0f} orbits, check 2) pulls it back. The sign",
        "and size of a trend in ω_z thus depend on the balloons' reflectivities and on the",
        "hub's Ixx − Iyy, both assumptions of parameters.md rather than data of the report.",
        "",
        f"![Case 2B]({ctx.img_rel('validation_case2b.png')})",
        "",
    )


def check_cases(ctx: Context, nominal_lin: dict) -> Section:
    sec = Section("5. The report's cases", "5-the-reports-cases")
    orbits = 5.0 if ctx.quick else 20.0
    sec.add(
        f"The three shipped scenarios on the nominal spacecraft (parameters.md), {orbits:g}",
        "orbits each, as shipped (rtol 1e-9, atol 1e-12) and at rtol 1e-11, atol 1e-14, through",
        "`lzeebe.runtime.simulate.simulate` (the same path as `lzeebe simulate`); the numbers",
        "are read back from trajectory.csv. θ1 is about the body x axis (the local vertical at",
        "the equilibrium), θ2 about y (the velocity), θ3 about z (the orbit normal).",
        "",
    )
    case1(ctx, orbits, sec, nominal_lin)
    case2a(ctx, orbits, sec, nominal_lin)
    case2b(ctx, orbits, sec, nominal_lin)
    return sec


# --------------------------------------------------------------------------------------------
# 6. Mode shapes
# --------------------------------------------------------------------------------------------

MU_VALUES = [0.0, 0.01, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0, 5.0, 10.0, 100.0, 1000.0]


def _hermite_matrices(n_el: int) -> tuple[np.ndarray, np.ndarray]:
    """Assembled Hermite-cubic stiffness and consistent mass of a beam on [0, 1], EI = ρ = 1,
    degrees of freedom (w, w') at each node, the clamped root's two removed."""
    le = 1.0 / n_el
    k_e = (
        np.array(
            [
                [12, 6 * le, -12, 6 * le],
                [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                [-12, -6 * le, 12, -6 * le],
                [6 * le, 2 * le**2, -6 * le, 4 * le**2],
            ]
        )
        / le**3
    )
    m_e = (
        le
        / 420
        * np.array(
            [
                [156, 22 * le, 54, -13 * le],
                [22 * le, 4 * le**2, 13 * le, -3 * le**2],
                [54, 13 * le, 156, -22 * le],
                [-13 * le, -3 * le**2, -22 * le, 4 * le**2],
            ]
        )
    )
    ndof = 2 * (n_el + 1)
    kk = np.zeros((ndof, ndof))
    mm = np.zeros((ndof, ndof))
    for e in range(n_el):
        s = slice(2 * e, 2 * e + 4)
        kk[s, s] += k_e
        mm[s, s] += m_e
    return kk[2:, 2:], mm[2:, 2:]


def _cantilever_flexibility(n_el: int) -> np.ndarray:
    """Exact static flexibility of the clamped beam (EI = 1, ℓ = 1) at the nodes, (w, w') for a
    unit force and a unit moment at each node: the inverse of the assembled Hermite stiffness
    (Hermite cubic elements are exact at the nodes in statics), free of its cond ≈ n⁴."""
    x = np.linspace(0.0, 1.0, n_el + 1)[1:]
    xx, a = x[:, None], x[None, :]
    lo, hi = np.minimum(xx, a), np.maximum(xx, a)
    flex = np.zeros((2 * n_el, 2 * n_el))
    flex[0::2, 0::2] = lo**2 * (3 * hi - lo) / 6  # w at x, unit force at a
    flex[1::2, 0::2] = np.where(xx <= a, xx * (2 * a - xx) / 2, a**2 / 2)  # w' at x, force at a
    flex[0::2, 1::2] = np.where(xx <= a, xx**2 / 2, a * xx - a**2 / 2)  # w at x, moment at a
    flex[1::2, 1::2] = lo  # w' at x, unit moment at a
    return flex


def fem_cantilever(mu: float, n_el: int = 200):
    """Lowest mode of a uniform clamped beam (EI = ρ = ℓ = 1) with tip mass μ from n_el Hermite
    cubic elements (consistent mass, tip mass on the last w): (βℓ, node x, node w).

    Solved as F M v = (1/ω²) v with F = K⁻¹ (the exact nodal flexibility) and M = L Lᵀ, i.e.
    the largest eigenvalue of the symmetric Lᵀ F L by scipy.linalg.eigh: well conditioned,
    where the smallest ω² of K v = ω² M v would lose ≈ cond(K) ε ≈ 1e-6 at 200 elements.
    """
    _, mm = _hermite_matrices(n_el)
    mm[-2, -2] += mu
    chol = np.linalg.cholesky(mm)
    c = chol.T @ _cantilever_flexibility(n_el) @ chol
    n = c.shape[0]
    lam, y = scipy.linalg.eigh(0.5 * (c + c.T), subset_by_index=[n - 1, n - 1])
    v = scipy.linalg.solve_triangular(chol.T, y[:, 0], lower=False)
    w = np.concatenate([[0.0], v[0::2]])
    return float(lam[0] ** -0.25), np.linspace(0.0, 1.0, n_el + 1), w


def check_modes(ctx: Context) -> Section:
    sec = Section("6. Boom mode shapes", "6-boom-mode-shapes")
    n_el = 100 if ctx.quick else 200
    rows, data = [], []
    for mu in MU_VALUES:
        root = first_root(mu)
        fem, x, w = fem_cantilever(mu, n_el)
        fem2 = fem_cantilever(mu, n_el // 2)[0]
        rich = fem + (fem - fem2) / 15.0  # the error falls as h⁴
        ray = (3.0 / (mu + 33.0 / 140.0)) ** 0.25
        mode = boom_mode(1.0, 1.0, 1.0, mu)
        om2 = mode.omega_rad_s**2
        bc = mode.d3phi(1.0) + mu * om2 * mode.phi(1.0)
        bc_rel = abs(bc) / (mu * om2 * abs(mode.phi(1.0))) if mu > 0 else abs(mode.d3phi(1.0))
        w_an = mode.phi(x)
        w_n = w * (w_an[-1] / w[-1])
        shape_err = float(np.max(np.abs(w_n - w_an)) / np.max(np.abs(w_an)))
        data.append(
            {
                "mu": mu,
                "root": root,
                "fem": fem,
                "rich": rich,
                "ray": ray,
                "bc": bc_rel,
                "shape": shape_err,
                "fem_rel": abs(root - fem) / root,
                "rich_rel": abs(root - rich) / root,
                "ray_rel": (ray - root) / root,
            }
        )
        rows.append(
            [
                fmt(mu),
                f"{root:.12f}",
                f"{fem:.12f}",
                f"{abs(root - fem) / root:.1e}",
                f"{abs(root - rich) / root:.1e}",
                f"{ray:.9f}",
                f"{(ray - root) / root:+.2e}",
                f"{bc_rel:.1e}",
                f"{shape_err:.1e}",
            ]
        )
    worst_fem = max(d["fem_rel"] for d in data)
    worst_rich = max(d["rich_rel"] for d in data)
    worst_bc = max(d["bc"] for d in data)
    ok_fem = worst_fem < 1e-10 and worst_rich < 1e-12
    ok_bc = worst_bc < 1e-9
    ok_mu0 = abs(data[0]["root"] - 1.87510407) < 5e-9
    kk20, _ = _hermite_matrices(20)
    inv_err = float(np.max(np.abs(kk20 @ _cantilever_flexibility(20) - np.eye(kk20.shape[0]))))

    ref = {
        "beta_l": 1.146443,
        "omega_rad_s": 0.0235115,
        "phi_tip": 0.758626,
        "b": 33.6879,
        "J": 1145.833,
        "k": 5.5279e-4,
        "G": 1.19822,
        "tip_ratio": 0.136731,
    }
    nb = boom_mode(25.0, 0.04, 5.0, 1.5)
    ref_rows, ok_ref = [], True
    for key, val in ref.items():
        got = getattr(nb, key)
        digits = len(re.sub(r"[^0-9]", "", str(val)).lstrip("0"))
        tol = 0.5 * 10 ** (math.floor(math.log10(abs(val))) - digits + 1)
        ok = abs(got - val) <= tol * 1.0001
        ok_ref &= ok
        ref_rows.append([key, str(val), f"{got:.9g}", "yes" if ok else "**no**"])
    period = 2 * math.pi / nb.omega_rad_s

    fig = Figure(figsize=(9.5, 4.0))
    a1, a2 = fig.subplots(1, 2)
    mus = np.array([d["mu"] for d in data])
    mplot = np.where(mus > 0, mus, 1e-3)
    grid = np.geomspace(1e-3, 1e3, 200)
    a1.semilogx(grid, [first_root(m) for m in grid], "-", label="frequency equation (modes.py)")
    a1.semilogx(mplot, [d["fem"] for d in data], "o", mfc="none", label=f"Hermite FEM, {n_el} el.")
    a1.semilogx(grid, (3 / (grid + 33 / 140)) ** 0.25, ":", label="Rayleigh (3/(μ+33/140))^¼")
    a1.set_xlabel("μ = M/(ρℓ)   (μ = 0 plotted at 1e-3)")
    a1.set_ylabel("βℓ")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3, which="both")
    floor = 1e-17
    a2.loglog(
        mplot, [max(d["fem_rel"], floor) for d in data], "o-", label=f"abs(root − FEM {n_el})/root"
    )
    a2.loglog(
        mplot,
        [max(d["rich_rel"], floor) for d in data],
        "d-",
        label="abs(root − FEM Richardson)/root",
    )
    a2.loglog(mplot, [d["ray_rel"] for d in data], "s-", label="(Rayleigh − root)/root")
    a2.loglog(mplot, [max(d["bc"], floor) for d in data], "^-", label="tip BC residual (rel.)")
    a2.set_xlabel("μ   (μ = 0 plotted at 1e-3)")
    a2.set_ylabel("relative difference")
    a2.legend(fontsize=7)
    a2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(ctx.img / "validation_modes.png", dpi=DPI)

    ray = {d["mu"]: d["ray_rel"] for d in data}
    sec.rows += [
        Row(
            "6a βℓ against Hermite FEM",
            f"rel. diff < 1e-10 ({n_el} el.), < 1e-12 (Richardson), μ = 0 … 1000",
            f"max {worst_fem:.1e}; {worst_rich:.1e}",
            ok_fem,
        ),
        Row("6b βℓ(μ = 0)", "1.87510407 (± 5e-9)", f"{data[0]['root']:.9f}", ok_mu0),
        Row(
            "6c tip-mass boundary condition",
            "abs(EIφ'''(ℓ) + Mω²φ(ℓ)) < 1e-9 relative",
            f"max {worst_bc:.1e}",
            ok_bc,
        ),
        Row(
            "6d §7 reference figures",
            "nominal boom matches every quoted digit",
            "all match" if ok_ref else "mismatch",
            ok_ref,
        ),
    ]
    sec.add(
        "βℓ is the first root of the frequency equation of §7 (runtime/modes.py: bracketing",
        "and brentq). The independent reference is written in this script: a finite-element",
        f"model of EI w'''' = ρω²w on [0, ℓ] with {n_el} Hermite cubic elements (consistent",
        "mass), clamped at the root, the tip mass added to the last translational degree of",
        "freedom (EI = ρ = ℓ = 1, M = μ, so βℓ = ω^½). It is solved with `scipy.linalg.eigh` in",
        "the flexibility form F M v = ω⁻² v, F = K⁻¹ the exact nodal flexibility of the clamped",
        "beam (Hermite elements are exact at the nodes in statics; the script checks",
        f"max abs(K F − 1) = {inv_err:.1e} at 20 elements): the direct K v = ω² M v loses",
        "≈ cond(K) ε ≈ 1e-6 in ω² at 200 elements. 'Richardson' is FEM(n) + (FEM(n) −",
        "FEM(n/2))/15 (error ∝ h⁴). No textbook table is quoted: the digits of published",
        "tables could not be checked here, and the FEM is converged far below their precision.",
        "",
        *table(
            [
                "μ",
                "βℓ, frequency eq.",
                f"βℓ, FEM ({n_el} el.)",
                "rel. diff",
                "rel. diff, Richardson",
                "Rayleigh",
                "Rayleigh error",
                "tip BC residual",
                "shape vs FEM",
            ],
            rows,
        ),
        "'tip BC residual' is abs(EIφ'''(ℓ) + Mω²φ(ℓ)) / (Mω² abs(φ(ℓ))) of the closed-form mode",
        "(for μ = 0: abs(φ'''(ℓ)), the free-end shear); 'shape vs FEM' is the largest nodal",
        "difference of the FEM eigenvector and φ (scaled to the same tip value) over max abs(φ).",
        "",
        "The Rayleigh estimate (3/(μ + 33/140))^¼ (static tip-load deflection shape; 33/140 of",
        f"the boom's mass acts at the tip) is high by {ray[0.0] * 100:.2f} % at μ = 0, "
        f"{ray[1.0] * 100:.3f} % at μ = 1,",
        f"{ray[1.5] * 100:.3f} % at the nominal μ = 1.5 and {ray[100.0] * 100:.1e} % at "
        "μ = 100: an upper bound (Rayleigh's quotient), within",
        f"{max(ray.values()) * 100:.2f} % over the whole range and better the heavier the tip.",
        "",
        "The nominal boom (ℓ = 25 m, ρ = 0.04 kg/m, EI = 5 N·m², M = 1.5 kg, μ = 1.5) against",
        "the reference figures of equations.md §7 (to the digits quoted there):",
        "",
        *table(["quantity", "§7", "modes.py", "matches"], ref_rows),
        f"(period 2π/ω = {period:.2f} s; §7: 267.24 s.)",
        "",
        f"![Mode check]({ctx.img_rel('validation_modes.png')})",
        "",
    )
    return sec


# --------------------------------------------------------------------------------------------
# The document
# --------------------------------------------------------------------------------------------


def machine() -> str:
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import casadi

    return (
        f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}; Python "
        f"{platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}, "
        f"CasADi {casadi.__version__}"
    )


def git_state() -> str:
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain"], cwd=ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "not a git checkout"
    return f"commit {head}" + (" with uncommitted changes" if dirty else "")


def write_document(ctx: Context, sections: list[Section], total_s: float) -> Path:
    now = dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M UTC")
    rows = [r for s in sections for r in s.rows]
    n_pass = sum(1 for r in rows if r.passed)
    n_fail = sum(1 for r in rows if r.passed is False)
    lines = [
        "# Validation of the LZEEBE model",
        "",
        "<!-- Generated by validation/validate.py; do not edit by hand. -->",
        "",
    ]
    if ctx.quick:
        lines += ["> **Quick run** (`--quick`): shortened runs; not the committed evidence.", ""]
    lines += [
        "Regenerate (document and every image) with",
        "",
        "```",
        "make validate            # = .venv/bin/python validation/validate.py",
        "```",
        "",
        f"Generated {now} on {machine()}; {git_state()}. Total wall time {total_s / 60:.1f} min"
        " ("
        + ", ".join(f"check {s.title.split('.')[0]}: {s.wall_s:.0f} s" for s in sections)
        + ").",
        "",
        f"**{n_pass} PASS, {n_fail} FAIL** of {len(rows)} criteria. A FAIL in check 5 is a",
        "place where the model, run as shipped, does not reproduce a statement of the report;",
        "each is explained in its section from linear theory or the parameters (the model is",
        "not tuned to agree).",
        "",
        "| check | criterion | measured | result |",
        "|---|---|---|---|",
    ]
    for s in sections:
        for r in s.rows:
            lines.append(
                f"| [{cell(r.check)}](#{s.anchor}) | {cell(r.criterion)} | "
                f"{cell(r.measured)} | "
                f"{verdict(r.passed)} |"
            )
    lines.append("")
    for s in sections:
        lines += [f"## {s.title}", "", *s.body]
    path = ctx.out / "validation.md"
    text = "\n".join(lines).rstrip() + "\n"
    path.write_text(text, encoding="utf-8")
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--quick",
        action="store_true",
        help="shorter runs (2-5 orbits, fewer steps); output to build/validation-quick",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder of validation.md (default docs/, or build/validation-quick/ "
        "with --quick); images go to OUT/img/",
    )
    ap.add_argument(
        "--keep-runs",
        type=Path,
        default=None,
        help="keep the simulation output folders here (default: a temporary folder)",
    )
    ap.add_argument("--only", default="123456", help="run only these checks (e.g. 45)")
    args = ap.parse_args(argv)
    out = args.out or (ROOT / ("build/validation-quick" if args.quick else "docs"))
    img = out / "img"
    img.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lzeebe-validate-") as tmp:
        runs = args.keep_runs or Path(tmp)
        runs.mkdir(parents=True, exist_ok=True)
        ctx = Context(args.quick, out, img, runs)
        sections: list[Section] = []
        nominal = None

        def timed(fn, *a):
            w0 = time.perf_counter()
            log(f"{fn.__name__} …")
            res = fn(*a)
            sec = res["section"] if isinstance(res, dict) else res
            sec.wall_s = time.perf_counter() - w0
            log(f"  done in {sec.wall_s:.1f} s")
            sections.append(sec)
            return res

        if "1" in args.only:
            timed(check_jacobi, ctx)
        if "2" in args.only or "5" in args.only:
            lin = timed(check_linear, ctx)
            nominal = lin["nominal"]
            if "2" not in args.only:
                sections.pop()
        if "3" in args.only:
            timed(check_independent, ctx)
        if "4" in args.only:
            timed(check_convergence, ctx)
        if "5" in args.only:
            timed(check_cases, ctx, nominal)
        if "6" in args.only:
            timed(check_modes, ctx)
        path = write_document(ctx, sections, time.perf_counter() - t0)
    rows = [r for s in sections for r in s.rows]
    for r in rows:
        log(f"{verdict(r.passed).strip('*'):5s} {r.check}: {r.measured}")
    log(f"wrote {path} ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
