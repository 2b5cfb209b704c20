"""The audit: each derived step beside the report's closed form, and ``generated/derivation.md``.

``audit_steps(d)`` compares; ``render_markdown(steps)`` writes what a reader follows from T and V
to [A] and {X} without opening the code.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import energy, report_forms
from .booms import PHI, X_ALONG, boom_axes, boom_position


@dataclass
class AuditStep:
    eq: str
    title: str
    derived: object
    outcome: str  # "matches", "differs: ...", or "derived" (no closed form to compare with)
    note: str = ""
    form: str = ""  # LaTeX of the report's form the step was compared with, where it is short

    @property
    def matches(self) -> bool:
        return self.outcome == "matches"


def difference(derived, closed, subs=None):
    """derived − closed, simplified element by element (after ``subs``)."""
    if isinstance(derived, sp.MatrixBase):
        diff = sp.Matrix(derived) - sp.Matrix(closed)
    else:
        diff = sp.sympify(derived - closed)
    if subs:
        diff = diff.xreplace(subs)

    def simp(e):
        e = sp.expand(e)
        if e != 0 and e.has(sp.sin, sp.cos, sp.tan):
            e = sp.simplify(e)
        return e

    return diff.applyfunc(simp) if isinstance(diff, sp.MatrixBase) else simp(diff)


def is_zero(diff) -> bool:
    if isinstance(diff, sp.MatrixBase):
        return all(e == 0 for e in diff)
    return diff == 0


def compare(derived, closed, subs=None) -> str:
    diff = difference(derived, closed, subs)
    return "matches" if is_zero(diff) else f"differs: derived − report = ${sp.latex(diff)}$"


def audit_steps(d) -> list[AuditStep]:
    """Every step of the derivation in the report's order, compared where the sheet has a form."""
    s = d.symbols
    m = d.model
    three = m.n_booms == 3
    beta = report_forms.report_angles(s) if three else {}
    out: list[AuditStep] = []

    def add(eq, title, derived, closed=None, subs=None, note="", form=""):
        outcome = "derived" if closed is None else compare(derived, closed, subs)
        out.append(AuditStep(eq, title, derived, outcome, note, form))

    add(
        "(10)",
        "[ℓ] from θ2 about y, −θ1 about x, θ3 about z",
        d["ell_euler"],
        report_forms.dcm_10(s.theta),
    )
    add("(12)", "[L] = [ℓ][R(ψ)][R(i)][R(λ_N)][R(α)]: body from inertial", d["L"])
    add("(32)", "{ℓ_a}: first column of [ℓ]", d["ell_a"], report_forms.dcm_10(s.theta)[:, 0])
    add("(56)", "{ℓ_c}: third column of [ℓ]", d["ell_c"], report_forms.dcm_10(s.theta)[:, 2])
    add("(55)", "[Θ] from vee(−∂[ℓ]/∂θ_j [ℓ]ᵀ)", d["Theta"], report_forms.theta_matrix_55(s.theta))
    add(
        "(55)",
        "det[Θ] = −cos θ1 (singular at θ1 = ±90°)",
        sp.simplify(d["Theta"].det()),
        -sp.cos(s.theta[0]),
    )
    w_54 = (
        d["Theta"] * sp.Matrix(sp.symbols("thetadot1:4", real=True)) + s.glob("Omega") * d["ell_c"]
    )
    add("(54)", "{ω} = [Θ]{θ̇} + Ω{ℓ_c}", w_54)
    if three:
        b2 = s.booms[1]
        r3 = sp.sqrt(3)
        u2 = sp.Matrix([-r3 / 2 * b2.qv, -b2.qv / 2, b2.qw]) * PHI
        add(
            "(22)–(23)",
            "u_2 for β_2 = 120°: −(√3/2)v_2 i − ½v_2 j + w_2 k",
            boom_position(b2) - X_ALONG * boom_axes(b2)[0],
            u2,
            beta,
        )
    triad = sp.Matrix.hstack(*boom_axes(s.booms[0]))
    add(
        "(22) check",
        "[e_i n_i w_i] orthonormal for every β_i, γ_i",
        sp.simplify(triad.T * triad),
        sp.eye(3),
    )
    add("(22) check", "w_i = e_i × n_i (right-handed)", triad[:, 0].cross(triad[:, 1]), triad[:, 2])
    add("(72)", "tip positions r_i(ℓ_i) + u_i(ℓ_i)", sp.Matrix.hstack(*d["tips"]))
    add(
        "(27)→(37)",
        "[J]: ∫((R·R)1 − RRᵀ)dm with the modal integrals (34)–(36)",
        d["J"],
        report_forms.inertia_37(s) if three else None,
        beta,
    )
    add(
        "(28)→(38)",
        "{K} = Σ∫(r_i + u_i) × u̇_i dm_i",
        d["K"],
        report_forms.momentum_38(s) if three else None,
        beta,
    )
    if three:
        diff = difference(d["K"], report_forms.momentum_38_as_scanned(s), beta)
        out.append(
            AuditStep(
                "(38) scan",
                "{K} against the scan's boom-3 terms of K_x",
                d["K"][0],
                f"differs: derived − scan = ${sp.latex(diff[0])}$",
                "The scan's −q6 q̇5 − (√3 b3 − q5) q̇6 is not what Eq. (28) integrates to; the "
                "derivation agrees with the sheet's corrected signs (and three-fold symmetry).",
            )
        )
    add("(43), (51)", "[K*] = ∂{K}/∂{q̇}", d["Kstar"])
    add(
        "(15)–(21)",
        "T = ½ωᵀ[J_hub]ω + ½Σ∫|ω × R + u̇|² dm, against (21)",
        d["T"],
        report_forms.kinetic_21(s, d["J"], d["K"]),
    )
    add("(31)", "V_G = −(Ω²/2)(tr[J] − 3{ℓ_a}ᵀ[J]{ℓ_a})", d["V_G"])
    add("(30), (39)", "V_EL = ½Σ(k_i + a_i G_i)(q_{2i−1}² + q_{2i}²), a_i held fixed", d["V_EL"])
    add("(39)", "a_i, the axial load factor", sp.Matrix(d["a_axial"]))
    # The sheet's checks of a_i: Earth-pointing body (ω = Ωc, [ℓ] = 1), boom along a, b, c.
    om = s.glob("Omega")
    earth_pointing = dict(zip(s.omega, [0, 0, om], strict=True))
    earth_pointing.update({s.dcm[r, c]: int(r == c) for r in range(3) for c in range(3)})
    bm = s.booms[0]
    a1 = energy.axial_load_factor(s, bm).xreplace(earth_pointing)
    in_plane = {bm.gamma: 0}
    add(
        "(39) check",
        "a = 3Ω² for a boom along the local vertical",
        a1.subs(in_plane | {bm.beta: 0}),
        3 * om**2,
    )
    add(
        "(39) check",
        "a = 0 for a boom along the velocity",
        a1.subs(in_plane | {bm.beta: sp.pi / 2}),
        0,
    )
    # Body x along the orbit normal c: ω = Ω x, and x ⊥ a (l11 = 0).
    along_c = {s.omega[0]: om, s.omega[1]: 0, s.omega[2]: 0, s.dcm[0, 0]: 0}
    a_c = energy.axial_load_factor(s, bm).xreplace(along_c).subs(in_plane | {bm.beta: 0})
    add("(39) check", "a = −Ω² for a boom along the orbit normal", a_c, -(om**2))
    add(
        "(39) check",
        "a = −Ω² for a boom out of the plane (γ = 90°), Earth-pointing",
        sp.simplify(a1.subs(bm.gamma, sp.pi / 2)),
        -(om**2),
    )
    add("(80)–(84)", "Rayleigh's function F = ½ΣC_i(q̇_{2i−1}² + q̇_{2i}²)", d["F"])
    add("(84), (88)", "Q_D = −∂F/∂q̇", d["Q_D"], report_forms.damping_84(s) if m.damping else None)
    if m.radiation:
        r, crd = sp.Symbol("r", positive=True), sp.Symbol("c_rd", real=True)
        add(
            "(68)",
            "magnitude of F over the lit hemisphere of a sphere",
            d["F_mag"],
            report_forms.force_magnitude_68(s.glob("I_c"), r, crd),
        )
        add("(71)", "{s_b} = [L]ŝ, the Sun → Earth line in body axes", d["sun_body"])
        add("(73)", "δW = Σ F_i·(δφ × R_i + δu_i(ℓ_i))", d["delta_W"])
        from .forces import balloon_forces

        fb = balloon_forces(s)
        add(
            "(74)",
            "Q_R = ∂δW/∂δq",
            d["Q_R"],
            report_forms.radiation_forces_74(s, fb) if three else None,
            beta,
        )
        add(
            "(75)–(76)",
            "N_R = ∂δW/∂δφ against Σ R_i × F_i",
            d["N_R"],
            report_forms.radiation_torque_76(d["tips"], fb),
        )
    add(
        "(47)–(48)",
        "N_G = [ℓ̃_a]∂V_G/∂{ℓ_a}, from V_G",
        d["N_G"],
        report_forms.gravity_torque_48(s, d["J"]) if m.gravity_gradient else None,
        form=r"N_{xG} = 3\Omega^2[(J_{zz}-J_{yy})\ell_{ya}\ell_{za} + J_{xy}\ell_{xa}\ell_{za}"
        r" - J_{xz}\ell_{xa}\ell_{ya} + J_{yz}(\ell_{za}^2-\ell_{ya}^2)],\ \ldots\ \text{(48)}",
        note="Compared with (48) written with the derived [J] (any β, any q).",
    )
    axial = dict(zip(energy.axial_load_symbols(s), d["a_axial"], strict=True))
    q_closed = report_forms.generalized_force_44(
        s, d["J"], d["K"], d["V_G"] + d["V_EL"], d["Q_R"] + d["Q_D"], d["Kstar"]
    ).xreplace(axial)
    add(
        "(40)–(44)",
        "Q*: Lagrange's equations for q, the terms free of accelerations",
        d["Q_star"],
        q_closed,
        form=r"Q^*_k = Q_k - \frac{\partial V}{\partial q_k} + \tfrac12\{\omega\}^T"
        r"\Big[\frac{\partial J}{\partial q_k}\Big]\{\omega\} + \{\omega\}^T"
        r"\Big\{\frac{\partial K}{\partial q_k}\Big\}"
        r" - \big(\{\dot K^*\}^T\{\omega\}\big)_k",
        note="Derived as d/dt(∂T/∂q̇_k) − ∂T/∂q_k + ∂V/∂q_k − Q_k = 0 with the accelerations "
        "moved to [A]; compared with (44) assembled from the derived [J], {K}, V and Q.",
    )
    kdot = sum(
        (d["Kstar"].diff(qk) * pk for qk, pk in zip(s.q, s.p, strict=True)),
        sp.zeros(*d["Kstar"].shape),
    )
    add("(52)", "[dK*/dt]{q̇} vanishes identically", kdot * sp.Matrix(s.p), sp.zeros(3, 1))
    add(
        "(46)→(52)–(53)",
        "N*: quasi-coordinate equations, the terms free of accelerations",
        d["N_star"],
        report_forms.moment_52(s, d["J"], d["K"], d["N_G"] + d["N_R"]),
        form=r"\{N^*\} = \{N\}_G + \{N\}_R - [\dot J]\{\omega\}"
        r" - [\tilde\omega]([J]\{\omega\} + \{K\})",
        note="Derived as d/dt(∂T/∂ω) + [ω̃]∂T/∂ω − N = 0 with the accelerations moved to [A].",
    )
    add(
        "(59)",
        "[A] dynamic block: [[1, K*ᵀ], [K*, J]]",
        d["A_dyn"],
        report_forms.block_A_59(s, d["J"], d["Kstar"]),
        form=r"\begin{bmatrix} 1 & [K^*]^T \\ [K^*] & [J] \end{bmatrix}"
        r"\begin{Bmatrix} \dot p \\ \dot\omega \end{Bmatrix} = "
        r"\begin{Bmatrix} Q^* \\ N^* \end{Bmatrix}",
    )
    add("(57)", "{θ̇} = [Θ]⁻¹({ω} − Ω{ℓ_c})", d["theta_rates"])
    block = (
        r"[A] = \begin{bmatrix} 1 & [K^*]^T & 0 & 0 \\ [K^*] & [J] & 0 & 0 \\"
        r" 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{bmatrix},\quad \{X\} = \begin{Bmatrix}"
        r" Q^* \\ N^* \\ p \\ [\Theta]^{-1}(\{\omega\} - \Omega\{\ell_c\})"
        r" \end{Bmatrix},\quad \{x\} = (p, \omega, q, \theta)"
    )
    add(
        "(59)–(61)",
        "[A] (Euler form)",
        d["A"],
        form=block,
        note="Assembled from the dynamic block (step '(59)') and the kinematic identities.",
    )
    add(
        "(60)–(61)",
        "{X} (Euler form)",
        d["X"],
        form=block,
        note="Q* and N* as derived above, then {p} and the kinematics (57).",
    )
    v_cons = d["V_G"] + energy.elastic_potential(s, axial=False)
    add(
        "§9",
        "Jacobi integral h = T2 − T0 + V from splitting T in the relative rates",
        d["h"],
        report_forms.jacobi_section9(s, d["J"], d["K"], v_cons),
    )
    return out


def _latex(obj, limit=6000) -> str:
    text = sp.latex(obj)
    if len(text) > limit:
        return ""
    return text


def _entries(obj, limit=30000) -> list[str]:
    """Element-by-element LaTeX of a matrix, for expressions too long to show whole."""
    if not isinstance(obj, sp.MatrixBase):
        tex = sp.latex(obj)
        return [tex] if len(tex) <= limit else []
    out = []
    for r in range(obj.rows):
        for c in range(obj.cols):
            if obj[r, c] == 0:
                continue
            tex = sp.latex(obj[r, c])
            label = f"[{r + 1}]" if obj.cols == 1 else f"[{r + 1},{c + 1}]"
            out.append(rf"{label}:\quad " + (tex if len(tex) <= limit else r"\text{(too long)}"))
    return out


def render_markdown(model, steps: list[AuditStep], findings: list[str]) -> str:
    """The audit document: one section per step, the LaTeX, and the outcome."""
    lines = [
        f"# Derivation audit: {model.name} ({model.n_booms} booms, "
        f"{model.modes_per_boom} mode per boom)",
        "",
        "Generated by `lzeebe derive --report`; do not edit. Each step gives the report's equation "
        "number, the expression the derivation reached (SymPy, rendered as LaTeX) and the outcome "
        "of comparing it with the closed form of `shared/paper/equations.md`: **matches** "
        "(the difference simplifies to zero), **differs** (the difference is shown), or "
        "**derived** (the sheet gives no separate closed form).",
        "",
        "Effects derived: " + ", ".join(k for k, v in model.as_dict().items() if v is True) + ".",
        "",
        "Symbols: q_k modal coordinates (q_{2i−1} in the plane, q_{2i} out of it), p_k = q̇_k, "
        "w_x, w_y, w_z = ω, l_{rc} the direction cosines [ℓ] (so {ℓ_a} = (l11, l21, l31), "
        "{ℓ_c} = (l13, l23, l33)), s_b the Sun → Earth line in body axes (Eq. 71), ν the sunlit "
        "fraction, ε_G and ε_A the switches of V_G and of the axial-force term (1 in the report).",
        "",
        "## Summary",
        "",
        "| step | equation | outcome |",
        "|---|---|---|",
    ]
    for k, st in enumerate(steps, 1):
        outcome = st.outcome if not st.outcome.startswith("differs") else "**differs**"
        lines.append(f"| {k}. {st.title} | {st.eq} | {outcome} |")
    if findings:
        lines += ["", "## Findings", ""] + [f"- {f}" for f in findings]
    lines += ["", "## Steps", ""]
    for k, st in enumerate(steps, 1):
        lines += [f"### {k}. {st.eq} {st.title}", ""]
        if st.form:
            lines += ["The report's form:", "", "$$", st.form, "$$", ""]
        tex = _latex(st.derived)
        if tex:
            lines += ["Derived:", "", "$$", tex, "$$", ""]
        else:
            n_ops = sp.count_ops(st.derived)
            lines += [
                f"Derived: {n_ops} operations, entry by entry (zero entries omitted):",
                "",
                "<details><summary>show the entries</summary>",
                "",
            ]
            for entry in _entries(st.derived):
                lines += ["$$", entry, "$$", ""]
            lines += ["</details>", ""]
        lines += [f"Outcome: {st.outcome}", ""]
        if st.note:
            lines += [st.note, ""]
    return "\n".join(lines) + "\n"
