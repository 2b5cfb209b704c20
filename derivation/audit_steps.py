"""The audit's steps, group by group in the report's order (frames, booms, mass, energies,
forces, Lagrange's equations, the first-order forms). Each group takes the derivation ``d`` and
the report's boom angles ``at`` (empty for a model the report has no forms for) and returns its
:class:`~.audit_step.AuditStep` list."""

from __future__ import annotations

import sympy as sp

from . import continuum, forces, frames, lagrange, report_forms
from .audit_step import compared, consistency, derived, model_input
from .booms import PHI, X_ALONG, boom_axes, boom_position
from .forces import balloon_forces


def frame_steps(d, at) -> list:
    s = d.symbols
    ell10 = report_forms.dcm_10(s.theta)
    theta_dot = sp.Matrix(sp.symbols("thetadot1:4", real=True))
    return [
        compared("(10)", "[ℓ] from θ2 about y, −θ1 about x, θ3 about z", d["ell_euler"], ell10),
        derived("(12)", "[L] = [ℓ][R(ψ)][R(i)][R(λ_N)][R(α)]: body from inertial", d["L"]),
        consistency("(32)", "{ℓ_a}: first column of [ℓ] (as step (10))", d["ell_a"], ell10[:, 0]),
        consistency("(56)", "{ℓ_c}: third column of [ℓ] (as step (10))", d["ell_c"], ell10[:, 2]),
        compared(
            "(55)",
            "[Θ] from vee(−∂[ℓ]/∂θ_j [ℓ]ᵀ)",
            d["Theta"],
            report_forms.theta_matrix_55(s.theta),
        ),
        compared(
            "(55)",
            "det[Θ] = −cos θ1 (singular at θ1 = ±90°)",
            sp.simplify(d["Theta"].det()),
            -sp.cos(s.theta[0]),
        ),
        derived(
            "(54)", "{ω} = [Θ]{θ̇} + Ω{ℓ_c}", d["Theta"] * theta_dot + s.glob("Omega") * d["ell_c"]
        ),
        derived("(57)", "{θ̇} = [Θ]⁻¹({ω} − Ω{ℓ_c})", d["theta_rates"]),
    ]


def boom_steps(d, at) -> list:
    s = d.symbols
    triad = sp.Matrix.hstack(*boom_axes(s.booms[0]))
    out = [
        consistency(
            "(22) check",
            "[e_i n_i w_i] orthonormal for every β_i, γ_i",
            sp.simplify(triad.T * triad),
            sp.eye(3),
        ),
        consistency(
            "(22) check",
            "w_i = e_i × n_i (right-handed)",
            triad[:, 0].cross(triad[:, 1]),
            triad[:, 2],
        ),
    ]
    if at:
        b2 = s.booms[1]
        r3 = sp.sqrt(3)
        out.append(
            compared(
                "(22)–(23)",
                "u_2 for β_2 = 120°: −(√3/2)v_2 i − ½v_2 j + w_2 k",
                boom_position(b2) - X_ALONG * boom_axes(b2)[0],
                sp.Matrix([-r3 / 2 * b2.qv, -b2.qv / 2, b2.qw]) * PHI,
                at,
            )
        )
    m = d.model.modes_per_boom
    kept = (
        "one bending mode per boom and direction"
        if m == 1
        else f"{m} bending modes per boom and direction"
    )
    out += [
        model_input(
            "(33)",
            kept,
            "The report represents each boom's displacement by the first bending mode of the "
            "fixed-base boom with its balloon: v_i = φ_i(x) q_{2i−1}, w_i = φ_i(x) q_{2i}. "
            + (
                ""
                if m == 1
                else f"This model keeps the first {m}: v_i = Σ_j φ_j(x) q_{{v,j}}, w_i = "
                "Σ_j φ_j(x) q_{w,j}, mass-orthonormal with the tip mass. "
            )
            + "The modes are computed by the runtime from the cantilever's frequency equation "
            "(§7; docs/validation.md checks them against a finite-element beam).",
        ),
        model_input(
            "(34)–(36)",
            "the modal integrals, and C the mass centre of the deformed body",
            "∫φ² dm = 1 (34), ∫xφ dm = b_i (35), ∫x² dm = J_i (36) define the parameters; the "
            "report assumes the mass centre does not move relative to xyz as the booms bend, which "
            "drops every term in ∫φ dm and the first-order term of the Earth's potential.",
        ),
        derived("(72)", "tip positions r_i(ℓ_i) + u_i(ℓ_i)", sp.Matrix.hstack(*d["tips"]), at),
    ]
    if m > 1:
        bm = s.booms[0]
        out.append(
            derived(
                "(35), (39), (84)",
                f"boom 1's modal integrals for {m} modes: b_j, k_j, G_jk, C_jk",
                sp.Matrix.vstack(
                    sp.Matrix([list(bm.bs)]),
                    sp.Matrix([list(bm.ks)]),
                    bm.G_matrix,
                    bm.C_matrix,
                ),
                note="Rows: b_j = ∫xφ_j dm (generalizes 35); k_j = ∫EIφ_j''² dx = ω_j², with "
                "∫EIφ_j''φ_k''dx = 0 for j ≠ k (39); G_jk = ∫[ρ(ℓ²−x²)/2 + Mℓ]φ_j'φ_k'dx, not "
                "diagonal (39); C_jk = ∫cφ_jφ_k dx (84, 88). ∫φ_jφ_k dm = δ_jk (34).",
            )
        )
    return out


def mass_steps(d, at) -> list:
    s = d.symbols
    out = []
    if at:
        out += [
            compared(
                "(27)→(37)",
                "[J]: ∫((R·R)1 − RRᵀ)dm with the modal integrals (34)–(36)",
                d["J"],
                report_forms.inertia_37(s),
                at,
                note="Entries of the matrix [J]: with the report's products J_xy = ∫xy dm the "
                "off-diagonal entries are [1,2] = −J_xy, [1,3] = −J_xz, [2,3] = −J_yz.",
            ),
            compared(
                "(27) scan",
                "[J] against the scan's sign of the boom-3 integral in J_xy",
                d["J"],
                report_forms.inertia_27_as_scanned(s),
                at,
                note="The scan's Eq. (27) shows a minus sign before the boom-3 integral of J_xy; "
                "its own closed form (37) does not follow it, and integrating the mass "
                "distribution gives (37) (step '(27)→(37)').",
            ),
            compared(
                "(28)→(38)",
                "{K} = Σ∫(r_i + u_i) × u̇_i dm_i",
                d["K"],
                report_forms.momentum_38(s),
                at,
            ),
            compared(
                "(38) scan",
                "{K} against the scan's boom-3 terms of K_x",
                d["K"],
                report_forms.momentum_38_as_scanned(s),
                at,
                note="The scan's −q6 q̇5 − (√3 b3 − q5) q̇6 is not what Eq. (28) integrates to; "
                "the derivation reaches the sheet's corrected +q6 q̇5 − (√3 b3 + q5) q̇6, which "
                "also follows from the three-fold symmetry.",
            ),
        ]
    else:
        out += [
            derived("(27)→(37)", "[J]: ∫((R·R)1 − RRᵀ)dm", d["J"]),
            derived("(28)→(38)", "{K} = Σ∫(r_i + u_i) × u̇_i dm_i", d["K"]),
        ]
    kdot = sum(
        (d["Kstar"].diff(qk) * pk for qk, pk in zip(s.q, s.p, strict=True)),
        sp.zeros(*d["Kstar"].shape),
    )
    out += [
        derived("(43), (51)", "[K*] = ∂{K}/∂{q̇}", d["Kstar"], at),
        compared("(52)", "[dK*/dt]{q̇} vanishes identically", kdot * sp.Matrix(s.p), sp.zeros(3, 1)),
        compared(
            "(15)–(21)",
            "T = ½ωᵀ[J_hub]ω + ½Σ∫|ω × R + u̇|² dm, against (21)",
            d["T"],
            report_forms.kinetic_21(s, d["J"], d["K"]),
            at,
            general=True,
            form=r"T = \tfrac12\{\omega\}^T[J]\{\omega\} + \{\omega\}^T\{K\}"
            r" + \tfrac12\sum_k \dot q_k^2",
            note="(21) written with the derived [J] and {K}; the comparison holds at every β, γ.",
        ),
    ]
    return out


def energy_steps(d, at) -> list:
    s = d.symbols
    m = d.model
    one_mode = m.modes_per_boom == 1
    om = s.glob("Omega")
    la = sp.Matrix(s.dcm[:, 0])
    a_syms = continuum.axial_load_symbols(s)
    out = []
    if m.gravity_gradient:
        out += [
            model_input(
                "(31)",
                "the Earth's potential to second order in |R|/R_c",
                "The point-mass potential −μ/|R_c a + R| is expanded to second order (the "
                "report's V_G); its first-order term vanishes with C the mass centre (step "
                "'(34)–(36)').",
            ),
            compared(
                "(31)",
                "V_G = −(Ω²/2)Σ∫(3(ℓ_a·R)² − R·R)dm, against −(Ω²/2)(tr[J] − 3ℓ_aᵀ[J]ℓ_a)",
                d["V_G"],
                report_forms.gravity_potential_31(s, d["J"]),
                at,
                general=True,
                unit_vectors=[la],
                form=r"V_G = -\frac{\Omega^2}{2}\left(\mathrm{tr}[J] - 3\{\ell_a\}^T[J]\{\ell_a\}"
                r"\right)",
                note="The sheet's form with the derived [J]; the two agree for a unit {ℓ_a} "
                "(the difference is reduced modulo |ℓ_a|² = 1), at every β, γ.",
            ),
        ]
    bm = s.booms[0]
    e1 = boom_axes(bm)[0]
    a1 = d["a_axial"][0]
    out.append(
        compared(
            "(39)",
            "a_1, the axial load factor, from the centrifugal and tidal acceleration along e_1",
            a1,
            report_forms.axial_load_39(s, bm, e1),
            at,
            general=True,
            note="The sheet's a_i = |ω|² − (ω·e_i)² + Ω²(3(ℓ_a·e_i)² − 1), compared at every β, γ.",
        )
    )
    earth_pointing = dict(zip(s.omega, [0, 0, om], strict=True))
    earth_pointing.update({s.dcm[r, c]: int(r == c) for r in range(3) for c in range(3)})
    along_c = {s.omega[0]: om, s.omega[1]: 0, s.omega[2]: 0, s.dcm[0, 0]: 0}
    ep = a1.xreplace(earth_pointing)
    out += [
        compared(
            "(39) check",
            "a = 3Ω² for a boom along the local vertical",
            ep.subs({bm.gamma: 0, bm.beta: 0}),
            3 * om**2,
        ),
        compared(
            "(39) check",
            "a = 0 for a boom along the velocity",
            ep.subs({bm.gamma: 0, bm.beta: sp.pi / 2}),
            0,
        ),
        compared(
            "(39) check",
            "a = −Ω² for a boom along the orbit normal",
            a1.xreplace(along_c).subs({bm.gamma: 0, bm.beta: 0}),
            -(om**2),
        ),
        compared(
            "(39) check",
            "a = −Ω² for a boom out of the plane (γ = 90°), Earth-pointing",
            sp.simplify(ep.subs(bm.gamma, sp.pi / 2)),
            -(om**2),
        ),
    ]
    c1 = continuum.boom_continuum(bm)
    out += [
        compared(
            "(39)",
            "P_1(x) = ∫_x^ℓ ρ a ξ dξ + M a ℓ: the axial force",
            continuum.axial_force(bm, a_syms[0]),
            report_forms.axial_force_39(continuum.X, a_syms[0], c1.rho, c1.M, bm.ltip),
        ),
        compared(
            "(30), (39)",
            "V_EL = ½Σ∫[P_i(v_i'² + w_i'²) + EI_i(v_i''² + w_i''²)]dx, in the modal integrals",
            d["V_EL"],
            report_forms.elastic_potential_39(s, a_syms),
            note="k_i = ∫EIφ''²dx and G_i = ∫[ρ(ℓ²−x²)/2 + Mℓ]φ'²dx by their definitions (39).",
        )
        if one_mode
        else derived(
            "(30), (39)",
            "V_EL = ½Σ∫[P_i(v_i'² + w_i'²) + EI_i(v_i''² + w_i''²)]dx, in the modal integrals",
            d["V_EL"],
            note="Generalizes (39): ½Σ_i Σ_jk (k_jδ_jk + ε_A a_i G_jk)(q_{v,j}q_{v,k} + "
            "q_{w,j}q_{w,k}).",
        ),
        model_input(
            "(39)",
            "a_i held fixed when V is differentiated",
            "As in the report, the axial load factor a_i is evaluated from the current state "
            "and held fixed when V is differentiated: the rotational equations take no torque "
            "from V_EL, and V_EL with a_i is no true potential (the Jacobi integral of §9 leaves "
            "it out).",
        ),
    ]
    if m.damping:
        out += [
            compared(
                "(80)–(84)",
                "F = ½Σ∫c_i(v̇_i² + ẇ_i²)dx over the booms, in the modal integral C_i = ∫cφ²dx",
                d["F"],
                report_forms.rayleigh_80(s),
            )
            if one_mode
            else derived(
                "(80)–(84)",
                "F = ½Σ∫c_i(v̇_i² + ẇ_i²)dx over the booms, in the modal integrals C_jk",
                d["F"],
                note="Generalizes (80)–(84): ½Σ_i Σ_jk C_jk(q̇_{v,j}q̇_{v,k} + q̇_{w,j}q̇_{w,k}).",
            ),
            compared(
                "(85)→(88)",
                "C_1 = ∫c_1φ_1²dx with c_1 = 2ζ_1ω_1ρ_1 (85)",
                continuum.modal_damping(bm),
                report_forms.modal_damping_88(c1.zeta, c1.omega, c1.M, bm.phi),
                note="∫ρφ²dx = 1 − Mφ(ℓ)² follows from the normalization (34): the balloon is "
                "not damped.",
            )
            if one_mode
            else derived(
                "(85)→(88)",
                "C_jk = ∫c_1φ_jφ_k dx with c_1 = 2ζ_1ω_1ρ_1 (85), boom 1",
                continuum.modal_damping(bm),
                note="Generalizes (88): the same distributed damping, tuned to the fundamental, "
                "projected onto the modes; ∫ρφ_jφ_k dx = δ_jk − Mφ_j(ℓ)φ_k(ℓ) by (34).",
            ),
            consistency(
                "(84)",
                "Q_D = −∂F/∂q̇",
                d["Q_D"],
                report_forms.damping_84(s) if one_mode else -d["F"].diff(sp.Matrix(s.p)),
            ),
        ]
    return out


def force_steps(d, at) -> list:
    s = d.symbols
    if not d.model.radiation:
        return []
    fb = balloon_forces(s)
    r, crd = sp.Symbol("r", positive=True), sp.Symbol("c_rd", real=True)
    out = [
        compared(
            "(68)",
            "magnitude of F over the lit hemisphere of a sphere",
            d["F_mag"],
            report_forms.force_magnitude_68(s.glob("I_c"), r, crd),
        ),
        derived("(71)", "{s_b} = [L]ŝ, the Sun → Earth line in body axes", d["sun_body"]),
    ]
    generic = forces.tip_force_symbols(s)
    work = forces.radiation_virtual_work(s, generic)
    out.append(derived("(73)", "δW = Σ F_i·(δφ × R_i + δu_i(ℓ_i))", work, at))
    q_generic = forces.radiation_generalized_forces(s, work)
    n_generic = forces.radiation_torque(s, work)
    actual = {
        c: v for f, fb_i in zip(generic, fb, strict=True) for c, v in zip(f, fb_i, strict=True)
    }
    if at:
        out.append(
            compared(
                "(74)",
                "Q_R = ∂δW/∂δq, with the tip forces F_i = (F_ix, F_iy, F_iz)",
                q_generic,
                report_forms.radiation_forces_74(s, generic),
                at,
            )
        )
    else:
        out.append(derived("(74)", "Q_R = ∂δW/∂δq", q_generic))
    out += [
        consistency(
            "(75)–(76)",
            "N_R = ∂δW/∂δφ against Σ R_i × F_i (the triple product)",
            n_generic,
            report_forms.radiation_torque_76(d["tips"], generic),
            at,
        ),
        consistency(
            "(68)–(74)",
            "Q_R and N_R of the equations: the above with F_i = ν|F_i|{s_b}",
            sp.Matrix.vstack(d["Q_R"], d["N_R"]),
            sp.Matrix.vstack(q_generic, n_generic).xreplace(actual),
            at,
            note="{s_b} = [L]ŝ (71): every balloon is pushed along the Sun → Earth line.",
        ),
    ]
    return out


def gravity_torque_steps(d, at) -> list:
    s = d.symbols
    if not d.model.gravity_gradient:
        return []
    generic = report_forms.generic_inertia()
    return [
        compared(
            "(47)–(48)",
            "N_G = [ℓ̃_a]∂V_G/∂{ℓ_a} for a body of any inertia [J], against (48)",
            lagrange.gravity_torque(s, report_forms.gravity_potential_31(s, generic)),
            report_forms.gravity_torque_48(s, generic),
            note="The sign of the products follows the report's J_xy = ∫xy dm, which enters [J] "
            "as −J_xy.",
        ),
        compared(
            "(47)–(48)",
            "N_G = [ℓ̃_a]∂V_G/∂{ℓ_a} from the derived V_G, against (48) with the derived [J]",
            d["N_G"],
            report_forms.gravity_torque_48(s, d["J"]),
            at,
            general=True,
        ),
    ]


def lagrange_steps(d, at) -> list:
    """The steps between T and Q*, N*, for q_1 and ω_x."""
    s = d.symbols
    potential = d["V_G"] + d["V_EL"]
    axial = dict(zip(continuum.axial_load_symbols(s), d["a_axial"], strict=True))
    eq_q = lagrange.elastic_terms(s, d["T"], potential, d["Q_R"] + d["Q_D"], 0)
    eq_w = lagrange.rotational_terms(s, d["T"], d["N_G"] + d["N_R"], 0)
    acc = list(s.dp) + list(s.domega)
    out = [
        derived("(40)", "q_1: ∂L/∂q̇_1 = ∂T/∂q̇_1", eq_q["dL_dqdot"], at),
        derived("(40)", "q_1: d/dt(∂L/∂q̇_1), by the chain rule", eq_q["d_dt"], at),
        derived("(40)", "q_1: ∂L/∂q_1 = ∂T/∂q_1 − ∂V/∂q_1 (a_i held fixed)", eq_q["dL_dq"], at),
        derived("(41)", "q_1: the generalized force Q_1 = Q_1R + Q_1D", eq_q["Q"], at),
        derived(
            "(40)–(41)",
            "q_1: the residual d/dt(∂L/∂q̇_1) − ∂L/∂q_1 − Q_1",
            eq_q["residual"].xreplace(axial),
            at,
        ),
        derived(
            "(45a)",
            "q_1: its split, the row of [A] (coefficients of ṗ, ω̇)",
            sp.Matrix([[eq_q["residual"].diff(v) for v in acc]]),
            at,
        ),
        consistency(
            "(45a)",
            "q_1: the rest, −residual at ṗ = ω̇ = 0, is the first entry of Q*",
            -eq_q["residual"].xreplace(axial).xreplace({v: 0 for v in acc}),
            d["Q_star"][0],
            at,
        ),
        derived("(46)", "ω_x: ∂T/∂ω_x", eq_w["dT_domega"], at),
        derived("(46)", "ω_x: d/dt(∂T/∂ω_x), by the chain rule", eq_w["d_dt"], at),
        derived("(46)", "ω_x: the gyroscopic term ([ω̃]∂T/∂ω)_x", eq_w["gyroscopic"], at),
        derived("(46)", "ω_x: the torque N_x = N_xG + N_xR", eq_w["N"], at),
        derived(
            "(46)",
            "ω_x: the residual d/dt(∂T/∂ω_x) + ([ω̃]∂T/∂ω)_x − N_x",
            eq_w["residual"],
            at,
        ),
        derived(
            "(52)",
            "ω_x: its split, the row of [A] (coefficients of ṗ, ω̇)",
            sp.Matrix([[eq_w["residual"].diff(v) for v in acc]]),
            at,
        ),
        consistency(
            "(52)",
            "ω_x: the rest, −residual at ṗ = ω̇ = 0, is the first entry of N*",
            -eq_w["residual"].xreplace({v: 0 for v in acc}),
            d["N_star"][0],
            at,
        ),
    ]
    q_closed = report_forms.generalized_force_44(
        s, d["J"], d["K"], potential, d["Q_R"] + d["Q_D"], d["Kstar"]
    ).xreplace(axial)
    out += [
        compared(
            "(40)–(44)",
            "Q*: Lagrange's equations for q, the terms free of accelerations",
            d["Q_star"],
            q_closed,
            at,
            general=True,
            form=r"Q^*_k = Q_k - \frac{\partial V}{\partial q_k} + \tfrac12\{\omega\}^T"
            r"\Big[\frac{\partial J}{\partial q_k}\Big]\{\omega\} + \{\omega\}^T"
            r"\Big\{\frac{\partial K}{\partial q_k}\Big\}"
            r" - \big(\{\dot K^*\}^T\{\omega\}\big)_k",
            note="(44) assembled from the derived [J], {K}, V and Q; it holds at every β, γ.",
        ),
        compared(
            "(46)→(52)–(53)",
            "N*: quasi-coordinate equations, the terms free of accelerations",
            d["N_star"],
            report_forms.moment_52(s, d["J"], d["K"], d["N_G"] + d["N_R"]),
            at,
            general=True,
            form=r"\{N^*\} = \{N\}_G + \{N\}_R - [\dot J]\{\omega\}"
            r" - [\tilde\omega]([J]\{\omega\} + \{K\})",
            note="(52) assembled from the derived [J], {K} and torques; it holds at every β, γ.",
        ),
        compared(
            "(59)",
            "[A] dynamic block: [[1, K*ᵀ], [K*, J]]",
            d["A_dyn"],
            report_forms.block_A_59(s, d["J"], d["Kstar"]),
            at,
            general=True,
            form=r"\begin{bmatrix} 1 & [K^*]^T \\ [K^*] & [J] \end{bmatrix}"
            r"\begin{Bmatrix} \dot p \\ \dot\omega \end{Bmatrix} = "
            r"\begin{Bmatrix} Q^* \\ N^* \end{Bmatrix}",
        ),
    ]
    return out


def first_order_steps(d, at) -> list:
    s = d.symbols
    block = (
        r"[A] = \begin{bmatrix} 1 & [K^*]^T & 0 & 0 \\ [K^*] & [J] & 0 & 0 \\"
        r" 0 & 0 & 1 & 0 \\ 0 & 0 & 0 & 1 \end{bmatrix},\quad \{X\} = \begin{Bmatrix}"
        r" Q^* \\ N^* \\ p \\ [\Theta]^{-1}(\{\omega\} - \Omega\{\ell_c\})"
        r" \end{Bmatrix},\quad \{x\} = (p, \omega, q, \theta)"
    )
    v_cons = d["V_G"] + continuum.elastic_potential(s, continuum.axial_load_symbols(s), axial=False)
    return [
        derived("(59)–(61)", "[A] (Euler form)", d["A"], at, form=block),
        derived("(60)–(61)", "{X} (Euler form)", d["X"], at, form=block),
        compared(
            "§9",
            "Jacobi integral h = T2 − T0 + V from splitting T in the relative rates",
            d["h"],
            report_forms.jacobi_section9(s, d["J"], d["K"], v_cons),
            at,
            general=True,
            form=r"h = T_2 - T_0 + V,\quad T_2 = \tfrac12\omega_r^T[J]\omega_r + \omega_r^T\{K\}"
            r" + \tfrac12\sum p_k^2,\quad T_0 = \tfrac12\Omega^2\ell_c^T[J]\ell_c",
        ),
    ]


def quaternion_steps(d, at) -> list:
    """The quaternion form: its [ℓ], its kinematics, and its [A] and {X} against the Euler form."""
    s = d.symbols
    e = s.quat
    ell_q = frames.quaternion_dcm(e)
    # The Euler sequence as a product of elementary quaternions: θ2 about y, −θ1 about x, θ3
    # about z (body from orbital), each q = (cos(φ/2), sin(φ/2) axis).
    th1, th2, th3 = s.theta

    def about(axis, angle):
        v = [0, 0, 0]
        v[axis] = sp.sin(angle / 2)
        return sp.Quaternion(sp.cos(angle / 2), *v)

    # Each elementary rotation of (10) is C(q) of q = (cos φ/2, sin φ/2 â); in Hamilton's
    # product the composition C(q1)C(q2) = C(q2 q1) puts them in the reverse order.
    qe = about(1, th2) * about(0, -th1) * about(2, th3)
    e_of_theta = {e[0]: qe.a, e[1]: qe.b, e[2]: qe.c, e[3]: qe.d}
    wr = sp.Matrix(sp.symbols("wr_x wr_y wr_z", real=True))
    rates = frames.quaternion_rates(e, wr)
    ell_dot = sum((ell_q.diff(ei) * ri for ei, ri in zip(e, rates, strict=True)), sp.zeros(3, 3))
    kinematics = (-frames.skew(wr) * ell_q).applyfunc(sp.factor)
    n = len(s.q)
    attitude = set(s.theta) | set(e)
    x_dyn = sp.Matrix.vstack(d["Q_star"], d["N_star"])
    lc = ell_q[:, 2]
    x_kin = frames.quaternion_rates(e, sp.Matrix(s.omega) - s.glob("Omega") * lc)
    return [
        consistency(
            "quaternion",
            "[ℓ] = ((e0² − ē·ē)1 + 2ēēᵀ − 2e0[ẽ])/|e|² is orthogonal",
            sp.simplify(ell_q.T * ell_q),
            sp.eye(3),
        ),
        compared(
            "quaternion, (10)",
            "[ℓ] of the quaternion of the Euler sequence equals (10)",
            sp.simplify(ell_q.xreplace(e_of_theta)),
            report_forms.dcm_10(s.theta),
            note="e = q_y(θ2) q_x(−θ1) q_z(θ3) (Hamilton's product), q_a(φ) = (cos φ/2, "
            "sin φ/2 â): the quaternion form describes the same attitudes as the Euler form.",
        ),
        compared(
            "quaternion kinematics",
            "ė0 = −½ē·ω_r, ē' = ½(e0ω_r + ē × ω_r) gives d[ℓ]/dt = −[ω̃_r][ℓ], as (55) for θ",
            ell_dot.applyfunc(sp.factor),
            kinematics,
            note="d[ℓ]/dt = −[ω̃_r][ℓ] is the relation step (55) derives [Θ] from.",
        ),
        consistency(
            "quaternion (59)–(61)",
            "[A_dyn] and {Q*, N*} hold the attitude only through [ℓ] (attitude symbols in each)",
            sp.Matrix(
                [len(d["A_dyn"].free_symbols & attitude), len(x_dyn.free_symbols & attitude)]
            ),
            sp.zeros(2, 1),
            note="So the quaternion form's [A] and {X} are the Euler form's dynamic block with "
            "[ℓ] = C(e)/|e|² (step 'quaternion, (10)': the Euler form's [ℓ] at the same "
            f"attitude), over the kinematic rows ṗ… = p and ė: {n + 3} + {n} + 4 states.",
        ),
        derived("quaternion (61)", "ė = ½ e ⊗ (ω − Ωℓ_c(e))", x_kin),
    ]


GROUPS = (
    frame_steps,
    boom_steps,
    mass_steps,
    energy_steps,
    force_steps,
    gravity_torque_steps,
    lagrange_steps,
    first_order_steps,
    quaternion_steps,
)
