"""Lowest bending mode of a LZEEBE boom and its modal integrals.

Each boom is a uniform cantilever (mass per length ρ, bending stiffness EI, length ℓ) clamped at
its root, a distance r0 from the spacecraft's mass centre C along the boom, with a tip mass M
(the balloon). Only the lowest mode is kept (report Eq. 33: v = φ q, w = φ q). With s the
distance from the root and x = r0 + s the distance from C (equations.md, section 7):

- βℓ is the first positive root of
  1 + cos βℓ cosh βℓ + μ βℓ (cos βℓ sinh βℓ − sin βℓ cosh βℓ) = 0, μ = M/(ρℓ);
  ω = β² √(EI/ρ).
- φ(s) = A [cosh βs − cos βs − σ (sinh βs − sin βs)],
  σ = (cosh βℓ + cos βℓ)/(sinh βℓ + sin βℓ), with A set by the normalization
  ∫ φ² dm = ∫ ρ φ² ds + M φ(ℓ)² = 1                                                 (Eq. 34)
  (dm = [ρ + M δ(s − ℓ)] ds, so q carries m·kg^½ and φ carries kg^-½).
- b = ∫ x φ dm = ∫ ρ (r0 + s) φ ds + M (r0 + ℓ) φ(ℓ)                                (Eq. 35)
- J = ∫ x² dm = ρ ((r0 + ℓ)³ − r0³)/3 + M (r0 + ℓ)²                                 (Eq. 36)
- k = ∫ EI φ''² ds, equal to ω² for the normalized mode (computed, then checked)    (Eq. 39)
- G = ∫ [ρ (X² − x²)/2 + M X] φ'² ds, X = r0 + ℓ: the axial-force integral of Eq. (39)
  for a boom whose root is offset from C (axial load a·x per unit mass, so V_EL gains
  ½ a G q²). With r0 = 0 it is the report's ∫ [ρ(ℓ² − x²)/2 + M ℓ] φ'² dx.
- Modal damping coefficient C = 2 ζ ω [1 − M φ(ℓ)²]                                (Eq. 88)
  (the balloon is undamped; 1 − M φ(ℓ)² is the share of modal mass in the boom).

The root is bracketed on a geometric grid over (0, 1.8752] (the frequency equation is
decreasing there for any μ ≥ 0; μ = 0 gives the clamped-free 1.8751041) and refined with
scipy.optimize.brentq; the integrals use 64-point Gauss–Legendre quadrature.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

_BETA_L_MAX = 1.8752  # just above the clamped-free root 1.87510407 (μ = 0)
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(64)


@dataclass(frozen=True)
class BoomMode:
    """First bending mode of a clamped boom with tip mass, normalized by ∫ φ² dm = 1.

    Attributes:
        beta_l: first root βℓ of the frequency equation (dimensionless).
        beta: β, 1/m.
        omega_rad_s: natural frequency ω = β² √(EI/ρ), rad/s.
        sigma: σ of the shape function (dimensionless).
        amplitude: normalization factor A of φ, kg^-½.
        phi_tip: φ(ℓ), kg^-½.
        b: ∫ x φ dm about C, kg^½·m (Eq. 35).
        J: ∫ x² dm of boom and tip mass about C, kg·m² (Eq. 36).
        k: ∫ EI φ''² ds = ω², s^-2 (Eq. 39).
        G: ∫ [ρ(X² − x²)/2 + M X] φ'² ds, dimensionless (Eq. 39).
        tip_ratio: 1 − M φ(ℓ)², dimensionless (Eq. 88).
    """

    beta_l: float
    beta: float
    omega_rad_s: float
    sigma: float
    amplitude: float
    phi_tip: float
    b: float
    J: float
    k: float
    G: float
    tip_ratio: float

    def phi(self, s):
        """φ(s), kg^-½; s the distance from the root, m (array-like)."""
        return self.amplitude * _shape_derivative(0, self.beta, self.sigma, s)

    def dphi(self, s):
        """φ'(s), kg^-½/m; s in m."""
        return self.amplitude * _shape_derivative(1, self.beta, self.sigma, s)

    def d2phi(self, s):
        """φ''(s), kg^-½/m²; s in m."""
        return self.amplitude * _shape_derivative(2, self.beta, self.sigma, s)

    def d3phi(self, s):
        """φ'''(s), kg^-½/m³; s in m."""
        return self.amplitude * _shape_derivative(3, self.beta, self.sigma, s)

    def damping(self, zeta: float) -> float:
        """Modal damping coefficient C = 2 ζ ω (1 − M φ(ℓ)²), 1/s (Eq. 88).

        Args:
            zeta: damping factor ζ of the boom's distributed damping (dimensionless, ≥ 0).
        """
        _check(zeta, "zeta", positive=False)
        return 2.0 * zeta * self.omega_rad_s * self.tip_ratio


def _shape_derivative(order: int, beta: float, sigma: float, s):
    """n-th s-derivative (n = order, 0..3) of cosh βs − cos βs − σ (sinh βs − sin βs)."""
    z = beta * np.asarray(s, dtype=float)
    ch, c, sh, sn = np.cosh(z), np.cos(z), np.sinh(z), np.sin(z)
    first, second = (
        (ch - c, sh - sn),
        (sh + sn, ch - c),
        (ch + c, sh + sn),
        (sh - sn, ch + c),
    )[order]
    return beta**order * (first - sigma * second)


def _check(value, name: str, positive: bool) -> None:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v) or (v <= 0.0 if positive else v < 0.0):
        kind = "finite positive" if positive else "finite non-negative"
        raise ValueError(f"{name} must be a {kind} number, got {value!r}")


def frequency_equation(beta_l, mu: float):
    """1 + cos z cosh z + μ z (cos z sinh z − sin z cosh z) at z = βℓ (dimensionless)."""
    z = np.asarray(beta_l, dtype=float)
    return 1.0 + np.cos(z) * np.cosh(z) + mu * z * (np.cos(z) * np.sinh(z) - np.sin(z) * np.cosh(z))


def first_root(mu: float) -> float:
    """First positive root βℓ of the frequency equation for tip-mass ratio μ = M/(ρℓ) ≥ 0."""
    grid = np.geomspace(1e-3, _BETA_L_MAX, 400)  # βℓ ≈ (3/μ)^¼ ≥ 1e-3 for μ up to ~3e12
    f = frequency_equation(grid, mu)
    if f[0] <= 0.0:
        raise ValueError(
            f"tip_mass_kg too large for the boom: mu = M/(rho*ell) = {mu!r} exceeds ~3e12"
        )
    i = int(np.argmax(f <= 0.0))  # first grid point past the sign change (f[-1] < 0 for μ ≥ 0)
    return brentq(frequency_equation, grid[i - 1], grid[i], args=(mu,), xtol=1e-15, rtol=1e-15)


def boom_mode(
    length_m: float,
    mass_per_length_kg_m: float,
    EI_N_m2: float,
    tip_mass_kg: float,
    root_radius_m: float = 0.0,
) -> BoomMode:
    """Lowest bending mode and modal integrals of one boom.

    Args:
        length_m: boom length ℓ, m (finite, > 0).
        mass_per_length_kg_m: mass per length ρ, kg/m (finite, > 0).
        EI_N_m2: bending stiffness EI, N·m² (finite, > 0).
        tip_mass_kg: tip (balloon) mass M, kg (finite, ≥ 0).
        root_radius_m: distance r0 of the clamped root from the mass centre C, m (finite, ≥ 0).

    Returns:
        The normalized mode (∫ φ² dm = 1) with b, J, k, G about C.
    """
    for value, name, positive in (
        (length_m, "length_m", True),
        (mass_per_length_kg_m, "mass_per_length_kg_m", True),
        (EI_N_m2, "EI_N_m2", True),
        (tip_mass_kg, "tip_mass_kg", False),
        (root_radius_m, "root_radius_m", False),
    ):
        _check(value, name, positive)
    ell, rho, EI, M, r0 = map(
        float, (length_m, mass_per_length_kg_m, EI_N_m2, tip_mass_kg, root_radius_m)
    )

    beta_l = first_root(M / (rho * ell))
    beta = beta_l / ell
    omega = beta**2 * math.sqrt(EI / rho)
    sigma = (math.cosh(beta_l) + math.cos(beta_l)) / (math.sinh(beta_l) + math.sin(beta_l))

    s = 0.5 * ell * (_GAUSS_X + 1.0)  # Gauss nodes on [0, ℓ]
    w = 0.5 * ell * _GAUSS_W
    psi, psi_tip = (
        _shape_derivative(0, beta, sigma, s),
        float(_shape_derivative(0, beta, sigma, ell)),
    )
    amplitude = 1.0 / math.sqrt(rho * float(w @ psi**2) + M * psi_tip**2)

    phi = amplitude * psi
    dphi = amplitude * _shape_derivative(1, beta, sigma, s)
    d2phi = amplitude * _shape_derivative(2, beta, sigma, s)
    phi_tip = amplitude * psi_tip
    X, x = r0 + ell, r0 + s
    b = rho * float(w @ (x * phi)) + M * X * phi_tip
    J = rho * (X**3 - r0**3) / 3.0 + M * X**2
    k = EI * float(w @ d2phi**2)
    G = float(w @ ((0.5 * rho * (X**2 - x**2) + M * X) * dphi**2))
    if not math.isclose(k, omega**2, rel_tol=1e-9):
        raise ArithmeticError(f"modal stiffness {k!r} differs from omega^2 = {omega**2!r}")
    return BoomMode(
        beta_l=beta_l,
        beta=beta,
        omega_rad_s=omega,
        sigma=sigma,
        amplitude=amplitude,
        phi_tip=phi_tip,
        b=b,
        J=J,
        k=k,
        G=G,
        tip_ratio=1.0 - M * phi_tip**2,
    )
