"""Physics checks of the boom modes and their modal integrals (equations.md §§ 2, 4, 5, 7)."""

import itertools
import math

import mpmath
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from lzeebe.runtime.modes import (
    MAX_MODES,
    BoomModes,
    _shape_derivative,
    boom_mode,
    boom_modes,
    frequency_equation,
    mode_roots,
)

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


# --------------------------------------------------------------------------------------------
# Higher modes (boom_modes)
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module", params=[0.0, 0.7], ids=["r0=0", "r0=0.7"])
def r0(request):
    return request.param


@pytest.fixture(scope="module")
def nominal3(r0):
    return boom_modes(**NOMINAL, root_radius_m=r0, count=3)


def _quad_cross(f, ell):  # for integrals that may vanish (an absolute floor instead)
    return quad(f, 0.0, ell, epsabs=1e-14, epsrel=1e-12, limit=200)[0]


def test_clamped_free_roots():
    modes = boom_modes(2.0, 0.3, 7.0, 0.0, count=3).modes
    for mode, quoted in zip(modes, (1.875104069, 4.694091133, 7.854757438), strict=True):
        assert mode.beta_l == pytest.approx(quoted, abs=1e-9)


@pytest.mark.parametrize("mu", [0.0, 0.01, 1.5, 100.0, 1e4])
def test_roots_against_high_precision(mu):
    # Each root refined in 40-digit arithmetic from the unscaled frequency equation.
    roots = mode_roots(mu, MAX_MODES)
    with mpmath.workdps(40):

        def f(z):
            return (
                1
                + mpmath.cos(z) * mpmath.cosh(z)
                + mu * z * (mpmath.cos(z) * mpmath.sinh(z) - mpmath.sin(z) * mpmath.cosh(z))
            )

        exact = [float(mpmath.findroot(f, mpmath.mpf(z))) for z in roots]
    assert roots == pytest.approx(exact, rel=2e-15)
    j = np.arange(2, MAX_MODES + 1)
    assert np.all((np.array(roots[1:]) > (j - 1) * math.pi) & (np.array(roots[1:]) < j * math.pi))
    assert roots[0] == boom_mode(1.0, 1.0, 1.0, mu).beta_l


def test_heavy_tip_gives_clamped_pinned_roots():
    # μ → ∞: the tip is held in translation but free to turn, tan z = tanh z.
    pinned = [
        brentq(
            lambda z: math.sin(z) * math.cosh(z) - math.cos(z) * math.sinh(z),
            j * math.pi,
            (j + 0.5) * math.pi,
            xtol=1e-15,
        )
        for j in range(1, MAX_MODES)
    ]
    assert mode_roots(1e12, MAX_MODES)[1:] == pytest.approx(pinned, rel=1e-11)


def test_first_mode_is_boom_mode(nominal3, r0):
    assert nominal3.modes[0] == boom_mode(**NOMINAL, root_radius_m=r0)
    for tip in (0.0, 0.2, 40.0):
        assert boom_modes(ELL, RHO, EI, tip, count=3).modes[0] == boom_mode(ELL, RHO, EI, tip)
    single = boom_modes(**NOMINAL)
    assert single.count == 1 and single.modes == (boom_mode(**NOMINAL),)
    assert single.G.shape == single.mass_products.shape == (1, 1)


@pytest.mark.parametrize("tip_mass", [0.0, 1.5, 40.0])
@pytest.mark.parametrize("r0", [0.0, 0.7])
def test_boundary_conditions_of_higher_modes(tip_mass, r0):
    for mode in boom_modes(ELL, RHO, EI, tip_mass, r0, count=3).modes:
        amp = abs(mode.amplitude)
        assert abs(mode.phi(0.0)) < 1e-14 * amp
        assert abs(mode.dphi(0.0)) < 1e-14 * amp * mode.beta
        assert abs(mode.d2phi(ELL)) < 1e-13 * amp * mode.beta**2
        tip_shear = EI * mode.d3phi(ELL)
        residual = tip_shear + tip_mass * mode.omega_rad_s**2 * mode.phi_tip
        assert abs(residual) < 1e-12 * EI * amp * mode.beta**3
        s, h = np.linspace(1.0, ELL - 1.0, 7), 1e-3
        d4 = (mode.d3phi(s + h) - mode.d3phi(s - h)) / (2 * h)
        scale = RHO * mode.omega_rad_s**2 * amp
        assert np.allclose(
            EI * d4, RHO * mode.omega_rad_s**2 * mode.phi(s), rtol=0, atol=1e-5 * scale
        )


def test_orthogonality(nominal3):
    om2 = np.array([m.omega_rad_s**2 for m in nominal3.modes])
    assert np.max(np.abs(nominal3.mass_products - np.eye(3))) < 1e-12
    stiff = (nominal3.stiffness_products - np.diag(om2)) / np.sqrt(np.outer(om2, om2))
    assert np.max(np.abs(stiff)) < 1e-12
    assert np.array_equal(np.diag(nominal3.stiffness_products), [m.k for m in nominal3.modes])
    for mode in nominal3.modes:
        assert mode.k == pytest.approx(mode.omega_rad_s**2, rel=1e-12)


@pytest.mark.parametrize("mu", [0.0, 1.5, 100.0])
def test_orthogonality_of_six_modes(mu):
    modes = boom_modes(1.0, 1.0, 1.0, mu, count=MAX_MODES)
    om2 = modes.omega_rad_s**2
    assert np.max(np.abs(modes.mass_products - np.eye(MAX_MODES))) < 1e-13
    stiff = (modes.stiffness_products - np.diag(om2)) / np.sqrt(np.outer(om2, om2))
    assert np.max(np.abs(stiff)) < 1e-13


def test_G_matrix(nominal3):
    G = nominal3.G
    assert G.shape == (3, 3)
    assert np.array_equal(G, G.T)
    assert np.array_equal(np.diag(G), [m.G for m in nominal3.modes])
    assert G[0, 0] == nominal3.modes[0].G
    assert np.all(np.linalg.eigvalsh(G) > 0)  # ∫ P φ'² > 0 for P > 0: positive definite
    assert abs(G[0, 1]) > 0.1 * math.sqrt(G[0, 0] * G[1, 1])  # really coupled


def _products(mj, mk, r0):
    """∫ φ_j φ_k dm, ∫ EI φ_j'' φ_k'' ds and G_jk of two modes by adaptive quadrature."""
    X = r0 + ELL

    def mass(s):
        return RHO * mj.phi(s) * mk.phi(s)

    def stiff(s):
        return EI * mj.d2phi(s) * mk.d2phi(s)

    def axial(s):
        return (0.5 * RHO * (X**2 - (r0 + s) ** 2) + M * X) * mj.dphi(s) * mk.dphi(s)

    tip = M * mj.phi_tip * mk.phi_tip
    return _quad_cross(mass, ELL) + tip, _quad_cross(stiff, ELL), _quad_cross(axial, ELL)


def test_cross_integrals_by_independent_quadrature():
    r0 = 0.7
    modes = boom_modes(**NOMINAL, root_radius_m=r0, count=3)
    m = modes.modes
    for j, k in itertools.product(range(3), repeat=2):
        mass, stiff, G = _products(m[j], m[k], r0)
        assert modes.mass_products[j, k] == pytest.approx(mass, abs=1e-12)
        scale = m[j].omega_rad_s * m[k].omega_rad_s
        assert modes.stiffness_products[j, k] == pytest.approx(stiff, abs=1e-11 * scale)
        assert modes.G[j, k] == pytest.approx(G, rel=1e-11, abs=1e-11)
    for mode in m:
        first = _quad_cross(lambda s, mode=mode: RHO * (r0 + s) * mode.phi(s), ELL)
        assert mode.b == pytest.approx(first + M * (r0 + ELL) * mode.phi_tip, rel=1e-11)
        assert mode.J == m[0].J


def test_higher_shapes_against_high_precision():
    # The cancellation-free form against 40-digit evaluation of the direct form; the direct
    # form in double precision loses ≈ ε cosh βℓ (here ≈ 1e-9 for mode 6).
    mode = boom_modes(ELL, RHO, EI, M, count=MAX_MODES).modes[-1]
    s = np.linspace(0.0, ELL, 41)
    with mpmath.workdps(40):
        z = mpmath.mpf(mode.beta_l)
        sig = (mpmath.cosh(z) + mpmath.cos(z)) / (mpmath.sinh(z) + mpmath.sin(z))
        y = [z * mpmath.mpf(v) / ELL for v in s]
        phi = np.array(
            [
                float(mpmath.cosh(t) - mpmath.cos(t) - sig * (mpmath.sinh(t) - mpmath.sin(t)))
                for t in y
            ]
        )
        d3 = np.array(
            [
                float(mpmath.sinh(t) - mpmath.sin(t) - sig * (mpmath.cosh(t) + mpmath.cos(t)))
                for t in y
            ]
        )
    phi, d3 = mode.amplitude * phi, mode.amplitude * mode.beta**3 * d3
    assert np.max(np.abs(mode.phi(s) - phi)) < 1e-14 * np.max(np.abs(phi))
    assert np.max(np.abs(mode.d3phi(s) - d3)) < 1e-14 * np.max(np.abs(d3))
    direct = mode.amplitude * _shape_derivative(0, mode.beta, mode.sigma, s)
    assert np.max(np.abs(direct - phi)) > 1e-11 * np.max(np.abs(phi))  # why the form matters
    assert frequency_equation(mode.beta_l, M / (RHO * ELL)) == pytest.approx(
        0.0, abs=1e-13 * math.cosh(mode.beta_l) * (1 + M / (RHO * ELL) * mode.beta_l)
    )


def test_modal_damping_matrix(nominal3):
    one = boom_modes(**NOMINAL)
    assert one.damping(0.01)[0, 0] == boom_mode(**NOMINAL).damping(0.01)
    assert one.damping(0.01).shape == (1, 1)
    zeta, m = 0.01, nominal3.modes
    C = nominal3.damping(zeta)
    assert np.array_equal(C, C.T)
    assert C[0, 0] == m[0].damping(zeta)
    for j, k in itertools.product(range(3), repeat=2):
        # ∫ c φ_j φ_k ds with c = 2ζω_1ρ, by independent quadrature
        boom_share = _products(m[j], m[k], 0.0)[0] - M * m[j].phi_tip * m[k].phi_tip
        direct = 2 * zeta * m[0].omega_rad_s * boom_share
        assert C[j, k] == pytest.approx(direct, rel=1e-10, abs=1e-16)
    assert np.all(nominal3.damping(0.0) == 0.0)
    with pytest.raises(ValueError, match="zeta"):
        nominal3.damping(-0.1)


def test_boom_modes_is_frozen(nominal3, r0):
    assert isinstance(nominal3, BoomModes)
    for a in (nominal3.G, nominal3.mass_products, nominal3.stiffness_products):
        with pytest.raises(ValueError):
            a[0, 1] = 0.0
    assert nominal3 == boom_modes(**NOMINAL, root_radius_m=r0, count=3)
    assert nominal3 != boom_modes(**NOMINAL, root_radius_m=r0 + 0.1, count=3)


@pytest.mark.parametrize("count", [0, 7, -1, 1.5, 2.0, "2", None, True])
def test_bad_count(count):
    with pytest.raises(ValueError, match="count"):
        boom_modes(**NOMINAL, count=count)


@pytest.mark.parametrize(
    "name, value",
    [("length_m", 0.0), ("EI_N_m2", "stiff"), ("tip_mass_kg", -1.0), ("root_radius_m", math.nan)],
)
def test_boom_modes_bad_input_names_the_argument(name, value):
    with pytest.raises(ValueError, match=name):
        boom_modes(**{**NOMINAL, "root_radius_m": 0.0, name: value}, count=3)
