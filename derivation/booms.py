"""Geometry of the booms and integration over their mass, Eqs. (22)–(23), (33)–(36).

A point of boom i at distance x from C, in body components::

    r_i + u_i = x e_i + φ_i(x) (q_{2i−1} n_i + q_{2i} w_i)                          (22), (23), (33)

with the boom axis e_i = (cos γ_i cos β_i, cos γ_i sin β_i, sin γ_i) at azimuth β_i and elevation
γ_i above the spacecraft plane, n_i = (−sin β_i, cos β_i, 0) horizontal and normal to the boom,
and w_i = e_i × n_i = (−sin γ_i cos β_i, −sin γ_i sin β_i, cos γ_i). The report's booms lie in
the plane: γ_i = 0 gives its e_i = (cos β_i, sin β_i, 0), n_i and w_i = k = (0, 0, 1). An
integral over
the boom's mass ``dm_i = [ρ_i + M_i δ(x − ℓ_i)] dx`` of a polynomial in x and φ_i(x) is carried
out by replacing each moment by its modal integral (:func:`modal_moment`).
"""

from __future__ import annotations

import sympy as sp

# Placeholders for the integration variable x and the mode shape φ_i(x) inside an integrand.
X_ALONG = sp.Symbol("x", real=True)  # distance along a boom from C (not {X}, the forcing)
PHI = sp.Symbol("varphi", real=True)


def boom_axes(boom) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """(e_i, n_i, w_i): along boom i, the direction of v_i, the direction of w_i. Eqs. (22)–(23).

    e_i = (cos γ cos β, cos γ sin β, sin γ),  n_i = (−sin β, cos β, 0),  w_i = e_i × n_i

    an orthonormal right-handed triad for every β_i, γ_i; at γ_i = 0 it is the report's
    (cos β_i, sin β_i, 0), (−sin β_i, cos β_i, 0), (0, 0, 1).
    """
    cb, sb = sp.cos(boom.beta), sp.sin(boom.beta)
    cg, sg = sp.cos(boom.gamma), sp.sin(boom.gamma)
    e = sp.Matrix([cg * cb, cg * sb, sg])
    n = sp.Matrix([-sb, cb, 0])
    w = sp.Matrix([-sg * cb, -sg * sb, cg])
    return e, n, w


def boom_position(boom) -> sp.Matrix:
    """r_i + u_i = x e_i + φ_i(x)(q_{2i−1} n_i + q_{2i} w_i), Eqs. (22)–(23), (33)."""
    e, n, w = boom_axes(boom)
    return X_ALONG * e + PHI * (boom.qv * n + boom.qw * w)


def boom_elastic_velocity(boom) -> sp.Matrix:
    """u̇_i = φ_i(x)(q̇_{2i−1} n_i + q̇_{2i} w_i), relative to the body axes, Eq. (23)."""
    _, n, w = boom_axes(boom)
    return PHI * (boom.pv * n + boom.pw * w)


def boom_tip_position(boom) -> sp.Matrix:
    """r_i(ℓ_i) + u_i(ℓ_i) with φ_i(ℓ_i) = phi_i, Eq. (72)."""
    return boom_position(boom).subs({X_ALONG: boom.ltip, PHI: boom.phi})


def modal_moment(boom, a: int, b: int):
    """∫ x^a φ_i^b dm_i as the report's modal integrals, Eqs. (34)–(36).

    ∫ φ² dm = 1 (34), ∫ x φ dm = b_i (35), ∫ x² dm = J_i (36); ∫ φ dm = 0 by the report's
    assumption that the mass centre does not move relative to xyz as the booms bend.
    """
    table = {(0, 2): sp.Integer(1), (1, 1): boom.b, (2, 0): boom.J, (0, 1): sp.Integer(0)}
    if (a, b) not in table:
        raise ValueError(f"no modal integral for ∫ x^{a} φ^{b} dm in the report's model")
    return table[(a, b)]


def integrate_over_boom(expr, boom):
    """∫ expr dm_i for an expression polynomial in x and φ_i(x) (the placeholders X_ALONG, PHI)."""
    expr = sp.expand(expr)
    if expr == 0:
        return sp.Integer(0)
    poly = sp.Poly(expr, X_ALONG, PHI)
    return sp.Add(*[c * modal_moment(boom, a, b) for (a, b), c in poly.terms()])


def integrate_over_booms(fn, booms):
    """Σ_i ∫ fn(boom_i) dm_i, element by element for a matrix-valued fn."""
    total = None
    for bm in booms:
        val = fn(bm)
        val = (
            val.applyfunc(lambda e, bm=bm: integrate_over_boom(e, bm))
            if isinstance(val, sp.MatrixBase)
            else integrate_over_boom(val, bm)
        )
        total = val if total is None else total + val
    return total
