"""Frames and direction cosines, Eqs. (1)–(12), (32), (54)–(56).

Every matrix here maps components: ``{x} = [R]{X}`` gives the components in the new frame of a
vector whose components in the old frame are {X} (the report's convention).
"""

from __future__ import annotations

import sympy as sp


def rotation_obliquity(alpha) -> sp.Matrix:
    """[R(α)], Eq. (2): equatorial X'Y'Z' from ecliptic XYZ (as the sheet writes it)."""
    c, s = sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rotation_node(lambda_n) -> sp.Matrix:
    """[R(λ_N)], Eq. (4): node axes X''Y''Z'' from X'Y'Z', a rotation λ_N about Z'."""
    return _about_z(lambda_n)


def rotation_inclination(incl) -> sp.Matrix:
    """[R(i)], Eq. (6): orbit-plane axes from the node axes, a rotation i about X''."""
    return _about_x(incl)


def rotation_latitude(psi) -> sp.Matrix:
    """[R(ψ)], Eq. (8): orbital axes abc from the orbit-plane axes; ψ = ψ0 + Ω t."""
    return _about_z(psi)


def _about_x(a) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, s], [0, -s, c]])


def _about_y(a) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def _about_z(a) -> sp.Matrix:
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def euler_dcm(theta) -> sp.Matrix:
    """[ℓ], Eqs. (9)–(10): body xyz from orbital abc, {x} = [ℓ]{a}.

    The rotation sequence of the report: θ2 about y, then −θ1 about x, then θ3 about z::

        [ℓ] = [R_z(θ3)] [R_x(−θ1)] [R_y(θ2)]
    """
    th1, th2, th3 = theta
    return _about_z(th3) * _about_x(-th1) * _about_y(th2)


def quaternion_dcm(e) -> sp.Matrix:
    """[ℓ] from a quaternion (e0; e1, e2, e3) of the body relative to abc, normalised inside::

        [ℓ] = ((e0² − ē·ē)·1 + 2 ē ēᵀ − 2 e0 [ẽ]) / (e0² + ē·ē)

    Dividing by |e|² keeps [ℓ] orthogonal even when the integrated quaternion drifts off unit norm.
    """
    e0, e1, e2, e3 = e
    ev = sp.Matrix([e1, e2, e3])
    n2 = e0**2 + e1**2 + e2**2 + e3**2
    m = (e0**2 - (ev.T * ev)[0]) * sp.eye(3) + 2 * ev * ev.T - 2 * e0 * skew(ev)
    return m / n2


def skew(v) -> sp.Matrix:
    """[ṽ], Eq. (47): the matrix with [ṽ]{u} = v × u."""
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def vee(m) -> sp.Matrix:
    """Inverse of :func:`skew` for a skew-symmetric matrix."""
    return sp.Matrix([m[2, 1], m[0, 2], m[1, 0]])


def orbital_from_inertial(psi, incl, lambda_n, alpha) -> sp.Matrix:
    """[R(ψ)][R(i)][R(λ_N)][R(α)]: orbital axes abc from inertial XYZ, the chain of Eq. (12)."""
    return (
        rotation_latitude(psi)
        * rotation_inclination(incl)
        * rotation_node(lambda_n)
        * rotation_obliquity(alpha)
    )


def body_from_inertial(ell, psi, incl, lambda_n, alpha) -> sp.Matrix:
    """[L] = [ℓ][R(ψ)][R(i)][R(λ_N)][R(α)], Eq. (12)."""
    return ell * orbital_from_inertial(psi, incl, lambda_n, alpha)


def local_vertical(ell) -> sp.Matrix:
    """{ℓ_a}, Eq. (32): body components of the local vertical a (first column of [ℓ])."""
    return ell[:, 0]


def orbit_normal(ell) -> sp.Matrix:
    """{ℓ_c}, Eq. (56): body components of the orbit normal c (third column of [ℓ])."""
    return ell[:, 2]


def euler_rate_matrix(theta) -> sp.Matrix:
    """[Θ], Eq. (55), derived: ω_r = [Θ]{θ̇} is the angular velocity of xyz relative to abc.

    For a direction-cosine matrix that maps abc components to body components,
    d[ℓ]/dt = −[ω̃_r][ℓ], so column j of [Θ] is vee(−(∂[ℓ]/∂θ_j)[ℓ]ᵀ).
    """
    ell = euler_dcm(theta)
    cols = [sp.simplify(vee(-ell.diff(th) * ell.T)) for th in theta]
    return sp.Matrix.hstack(*cols)


def quaternion_rates(e, omega_r) -> sp.Matrix:
    """ė for the quaternion of :func:`quaternion_dcm`, given ω_r in body components::

        ė0 = −½ ē·ω_r,   ē' = ½ (e0 ω_r + ē × ω_r)

    (consistent with d[ℓ]/dt = −[ω̃_r][ℓ]; the tests check it against the DCM rate).
    """
    e0 = e[0]
    ev = sp.Matrix(e[1:])
    w = sp.Matrix(omega_r)
    de0 = -(ev.T * w)[0] / 2
    dev = (e0 * w + ev.cross(w)) / 2
    return sp.Matrix([de0, *dev])


def angular_velocity(theta_matrix, theta_dot, omega_orbit, ell_c) -> sp.Matrix:
    """{ω} = [Θ]{θ̇} + Ω{ℓ_c}, Eq. (54): inertial angular velocity, body components."""
    return theta_matrix * sp.Matrix(theta_dot) + omega_orbit * ell_c
