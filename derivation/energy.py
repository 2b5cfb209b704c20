"""Inertia, kinetic energy, potential energy and Rayleigh's function, Eqs. (15)–(39), (80)–(88).

Each function takes the model's symbols (:class:`~lzeebe.derivation.symbols.ModelSymbols`) and
returns SymPy objects. Vectors are body components; ω is the inertial angular velocity.
"""

from __future__ import annotations

import sympy as sp

from .booms import (
    boom_axes,
    boom_elastic_velocity,
    boom_position,
    integrate_over_boom,
    integrate_over_booms,
)
from .frames import local_vertical


def hub_inertia(s) -> sp.Matrix:
    """Hub inertia about C with the report's products J_xyo = ∫xy dm, Eq. (37)::

    [[Jxxo, −Jxyo, −Jxzo], [−Jxyo, Jyyo, −Jyzo], [−Jxzo, −Jyzo, Jzzo]]
    """
    h = s.hub
    return sp.Matrix(
        [
            [h["xx"], -h["xy"], -h["xz"]],
            [-h["xy"], h["yy"], -h["yz"]],
            [-h["xz"], -h["yz"], h["zz"]],
        ]
    )


def inertia_matrix(s) -> sp.Matrix:
    """[J] of the deformed spacecraft about C, Eq. (27) → (37)::

    [J] = [J_hub] + Σ_i ∫ ((R·R)[1] − R Rᵀ) dm_i,   R = r_i + u_i
    """

    def integrand(bm):
        r = boom_position(bm)
        return (r.T * r)[0] * sp.eye(3) - r * r.T

    return hub_inertia(s) + integrate_over_booms(integrand, s.booms)


def elastic_momentum(s) -> sp.Matrix:
    """{K} = Σ_i ∫ (r_i + u_i) × u̇_i dm_i, Eq. (28) → (38)."""
    return integrate_over_booms(
        lambda bm: boom_position(bm).cross(boom_elastic_velocity(bm)), s.booms
    )


def elastic_momentum_matrix(s) -> sp.Matrix:
    """[K*] with {K} = [K*]{q̇}, K*_rc = ∂K_r/∂q̇_c, Eqs. (43), (51)."""
    return elastic_momentum(s).jacobian(s.p)


def kinetic_energy(s) -> sp.Expr:
    """T from the velocity field, Eqs. (15)–(21)::

        T = ½ ωᵀ[J_hub]ω + ½ Σ_i ∫ (ω × R + u̇_i)·(ω × R + u̇_i) dm_i

    which the report writes T = ½{ω}ᵀ[J]{ω} + {ω}ᵀ{K} + ½ Σ_k q̇_k² (21).
    """
    w = sp.Matrix(s.omega)

    def integrand(bm):
        v = w.cross(boom_position(bm)) + boom_elastic_velocity(bm)
        return (v.T * v)[0] / 2

    hub = (w.T * hub_inertia(s) * w)[0] / 2
    return hub + sum(integrate_over_boom(integrand(bm), bm) for bm in s.booms)


def gravity_potential(s, inertia) -> sp.Expr:
    """V_G = −(Ω²/2)(tr[J] − 3{ℓ_a}ᵀ[J]{ℓ_a}), Eq. (31) (a constant dropped).

    {ℓ_a} is left as the first column of the direction-cosine symbols, Eq. (32), so that the
    gravity torque can be taken as the derivative with respect to a rotation of the body. The
    switch ε_G multiplies it (1 in the report).
    """
    la = local_vertical(s.dcm)
    omega = s.glob("Omega")
    return -s.glob("eps_G") * omega**2 / 2 * (inertia.trace() - 3 * (la.T * inertia * la)[0])


def axial_load_factor(s, boom) -> sp.Expr:
    """a_i = |ω|² − (ω·e_i)² + Ω²(3(ℓ_a·e_i)² − 1): axial load per unit mass per unit x, Eq. (39).

    Centrifugal part |ω × e_i|² plus the gravity-gradient part of the axial load along e_i.
    """
    w = sp.Matrix(s.omega)
    e, _, _ = boom_axes(boom)
    la = local_vertical(s.dcm)
    omega = s.glob("Omega")
    return (w.T * w)[0] - (w.T * e)[0] ** 2 + omega**2 * (3 * (la.T * e)[0] ** 2 - 1)


def axial_load_symbols(s) -> list[sp.Symbol]:
    """Symbols a_i standing for the axial load factors while V is differentiated."""
    return [sp.Symbol(f"a{bm.i}", real=True) for bm in s.booms]


def elastic_potential(s, axial: bool = True) -> sp.Expr:
    """V_EL = ½ Σ_i (k_i + ε_A a_i G_i)(q_{2i−1}² + q_{2i}²), Eqs. (30), (39).

    Flexure ½∫EI(v''² + w''²)dx with (33) gives the k_i term; the axial force
    P_i(x) = a_i[ρ_i(ℓ_i² − x²)/2 + M_iℓ_i] in ½∫P_i(v'² + w'²)dx gives the G_i term. As in
    the report, a_i is held fixed when V is differentiated: it appears as the symbol ``a_i``
    (:func:`axial_load_symbols`), to be replaced by :func:`axial_load_factor` afterwards.
    """
    eps = s.glob("eps_A") if axial else 0
    a = axial_load_symbols(s)
    return sum(
        (bm.k + eps * ai * bm.G) * (bm.qv**2 + bm.qw**2) / 2
        for bm, ai in zip(s.booms, a, strict=True)
    )


def rayleigh_dissipation(s) -> sp.Expr:
    """F = ½ Σ_i C_i (q̇_{2i−1}² + q̇_{2i}²), Eqs. (80)–(84), with C_i of (88)."""
    return sum(bm.C * (bm.pv**2 + bm.pw**2) / 2 for bm in s.booms)


def damping_forces(s, rayleigh) -> sp.Matrix:
    """Q_kD = −∂F/∂q̇_k, Eq. (84)."""
    return sp.Matrix([-rayleigh.diff(pk) for pk in s.p])


def jacobi_integral(s, kinetic, potential_conservative) -> sp.Expr:
    """h = T2 − T0 + V, equations.md §9, derived by splitting T in the relative rates.

    With ω = ω_r + Ω{ℓ_c}, T(ω_r, q̇) = T2 + T1 + T0 by degree in (ω_r, q̇); h is written back in
    terms of ω (ω_r = ω − Ωℓ_c) so that it evaluates on the state.
    """
    lam = sp.Symbol("lambda_", positive=True)
    wr = sp.Matrix(sp.symbols("wr_x wr_y wr_z", real=True))
    omega = s.glob("Omega")
    lc = s.dcm[:, 2]
    sub = {w: lam * wr[j] + omega * lc[j] for j, w in enumerate(s.omega)}
    sub.update({pk: lam * pk for pk in s.p})
    t_scaled = sp.expand(kinetic.xreplace(sub))
    t2 = t_scaled.coeff(lam, 2)
    t0 = t_scaled.coeff(lam, 0)
    h = t2 - t0 + potential_conservative
    back = {wr[j]: s.omega[j] - omega * lc[j] for j in range(3)}
    return h.xreplace(back)
