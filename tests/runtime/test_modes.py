"""Physics checks of the boom mode and its modal integrals (equations.md, sections 2, 4, 5, 7)."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from lzeebe.runtime.modes import boom_mode

NOMINAL = dict(length_m=25.0, mass_per_length_kg_m=0.04, EI_N_m2=5.0, tip_mass_kg=1.5)
ELL, RHO, EI, M = 25.0, 0.04, 5.0, 1.5


@pytest.fixture(scope="module")
def nominal():
    return boom_mode(**NOMINAL)


def _quad(f, ell):
    return quad(f, 0.0, ell, epsabs=0.0, epsrel=1e-12, limit=200)[0]


# equations.md section 7, each to half a unit in its last quoted digit.
@pytest.mark.parametrize(
    "name, quoted",
    [
        ("beta_l", "1.146443"),
        ("omega_rad_s", "0.0235115"),
        ("phi_tip", "0.758626"),
        ("b", "33.6879"),
        ("J", "1145.833"),
        ("k", "5.5279e-4"),
        ("G", "1.19822"),
        ("tip_ratio", "0.136731"),
    ],
)
def test_reference_figures_of_nominal_boom(nominal, name, quoted):
    mantissa, _, exponent = quoted.partition("e")
    ulp = 10.0 ** (-len(mantissa.partition(".")[2]) + int(exponent or 0))
    assert getattr(nominal, name) == pytest.approx(float(quoted), abs=0.5 * ulp)


def test_nominal_period(nominal):
    assert 2 * math.pi / nominal.omega_rad_s == pytest.approx(267.24, abs=0.005)


def test_clamped_free_cantilever_without_tip_mass():
    mode = boom_mode(2.0, 0.3, 7.0, 0.0)
    assert mode.beta_l == pytest.approx(1.8751041, abs=1e-7)
    # Classic results: φ(ℓ) = 2/√(ρℓ) for the mass-normalized mode, and the flapwise Southwell
    # coefficient of a beam clamped on the spin axis, G = 1.1933 (mass-normalized, r0 = 0).
    assert mode.phi_tip == pytest.approx(2.0 / math.sqrt(0.3 * 2.0), rel=1e-12)
    assert mode.G == pytest.approx(1.1933, abs=1e-4)
    assert mode.tip_ratio == 1.0


@pytest.mark.parametrize("mu", [1e2, 1e3, 1e4])
def test_heavy_tip_mass_limit(mu):
    # Massless-beam limit: ω² = 3EI/(Mℓ³), i.e. βℓ = (3/μ)^¼. The leading correction is the
    # boom's effective mass 33/140 ρℓ, so (3/μ)^¼ overestimates βℓ by ≈ 0.059/μ (relative);
    # the Rayleigh form (3/(μ + 33/140))^¼ is good to O(1/μ²).
    mode = boom_mode(ELL, RHO, EI, mu * RHO * ELL)
    assert mode.beta_l == pytest.approx((3.0 / mu) ** 0.25, rel=0.07 / mu)
    assert mode.beta_l != pytest.approx((3.0 / mu) ** 0.25, rel=0.05 / mu)
    assert mode.beta_l == pytest.approx((3.0 / (mu + 33 / 140)) ** 0.25, rel=0.02 / mu**2)


@pytest.mark.parametrize("tip_mass", [0.0, 0.2, 1.5, 40.0])
def test_boundary_conditions(tip_mass):
    mode = boom_mode(ELL, RHO, EI, tip_mass)
    scale = abs(mode.phi_tip) / ELL**3
    assert abs(mode.phi(0.0)) < 1e-12 * abs(mode.phi_tip)
    assert abs(mode.dphi(0.0)) < 1e-12 * abs(mode.phi_tip) / ELL
    assert abs(mode.d2phi(ELL)) < 1e-10 * abs(mode.phi_tip) / ELL**2
    tip_shear = EI * mode.d3phi(ELL)
    residual = tip_shear + tip_mass * mode.omega_rad_s**2 * mode.phi_tip
    assert abs(residual) < 1e-10 * max(abs(tip_shear), EI * scale)
    # Field equation EI φ'''' = ρ ω² φ, checked by differentiating φ''' numerically.
    s, h = np.linspace(1.0, ELL - 1.0, 7), 1e-3
    d4 = (mode.d3phi(s + h) - mode.d3phi(s - h)) / (2 * h)
    assert np.allclose(EI * d4, RHO * mode.omega_rad_s**2 * mode.phi(s), rtol=1e-6, atol=0)


@pytest.mark.parametrize("r0", [0.0, 0.6])
def test_integrals_by_independent_quadrature(r0):
    mode = boom_mode(**NOMINAL, root_radius_m=r0)
    X = r0 + ELL
    mass = _quad(lambda s: RHO * mode.phi(s) ** 2, ELL) + M * mode.phi(ELL) ** 2
    b = _quad(lambda s: RHO * (r0 + s) * mode.phi(s), ELL) + M * X * mode.phi(ELL)
    k = _quad(lambda s: EI * mode.d2phi(s) ** 2, ELL)

    def axial(s):  # P/a: ∫ρ x dx from x to X plus the tip's M X
        return 0.5 * RHO * (X**2 - (r0 + s) ** 2) + M * X

    G = _quad(lambda s: axial(s) * mode.dphi(s) ** 2, ELL)
    # Integration by parts: ∫Pφ'² = [Pφφ']₀ˡ − ∫φ(P'φ' + Pφ''), P' = −ρx.
    G_parts = M * X * mode.phi(ELL) * mode.dphi(ELL) - _quad(
        lambda s: mode.phi(s) * (-RHO * (r0 + s) * mode.dphi(s) + axial(s) * mode.d2phi(s)), ELL
    )
    assert mass == pytest.approx(1.0, rel=1e-12)
    assert mode.b == pytest.approx(b, rel=1e-12)
    assert mode.k == pytest.approx(k, rel=1e-11)
    assert mode.k == pytest.approx(mode.omega_rad_s**2, rel=1e-8)
    assert mode.G == pytest.approx(G, rel=1e-11)
    assert mode.G == pytest.approx(G_parts, rel=1e-10)
    # 1 − Mφ(ℓ)² is the boom's own share of the (unit) modal mass.
    assert mode.tip_ratio == pytest.approx(_quad(lambda s: RHO * mode.phi(s) ** 2, ELL), rel=1e-10)


def test_root_offset(nominal):
    r0 = 0.6
    mode = boom_mode(**NOMINAL, root_radius_m=r0)
    X = r0 + ELL
    assert mode.omega_rad_s == nominal.omega_rad_s
    assert mode.phi_tip == nominal.phi_tip
    assert mode.J == pytest.approx(RHO * (X**3 - r0**3) / 3 + M * X**2, rel=1e-14)
    assert mode.J > nominal.J
    first_moment = _quad(lambda s: RHO * nominal.phi(s), ELL) + M * nominal.phi_tip
    assert mode.b == pytest.approx(nominal.b + r0 * first_moment, rel=1e-12)
    # The axial force grows with the offset (centrifugal arm r0 + s), so G does too.
    assert mode.G > nominal.G


def test_damping(nominal):
    c = nominal.damping(0.01)
    assert c == pytest.approx(2 * 0.01 * nominal.omega_rad_s * (1 - M * nominal.phi_tip**2))
    assert c / (2 * nominal.omega_rad_s) == pytest.approx(0.01 * 0.136731, rel=1e-5)
    assert nominal.damping(0.0) == 0.0
    with pytest.raises(ValueError, match="zeta"):
        nominal.damping(-0.1)


def test_shape_functions_are_vectorised(nominal):
    s = np.linspace(0.0, ELL, 11).reshape(1, 11)
    for f in (nominal.phi, nominal.dphi, nominal.d2phi, nominal.d3phi):
        assert f(s).shape == (1, 11)
    assert nominal.phi(ELL) == pytest.approx(nominal.phi_tip, rel=1e-14)


@pytest.mark.parametrize(
    "name, value",
    [
        ("length_m", 0.0),
        ("length_m", math.inf),
        ("mass_per_length_kg_m", -0.04),
        ("mass_per_length_kg_m", math.nan),
        ("EI_N_m2", 0.0),
        ("EI_N_m2", "stiff"),
        ("tip_mass_kg", -1.0),
        ("tip_mass_kg", math.inf),
        ("root_radius_m", -0.5),
        ("root_radius_m", math.nan),
    ],
)
def test_bad_input_names_the_argument(name, value):
    with pytest.raises(ValueError, match=name):
        boom_mode(**{**NOMINAL, "root_radius_m": 0.0, name: value})
