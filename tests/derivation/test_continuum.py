"""The potential energies and the damping derived from the booms as continua and from the
Earth's potential (derivation/continuum.py, gravity.py), against direct computations."""

import numpy as np
import pytest
import sympy as sp

from lzeebe.derivation import continuum, gravity
from lzeebe.derivation.booms import boom_position, integrate_over_boom
from lzeebe.derivation.energy import hub_inertia, inertia_matrix
from lzeebe.derivation.frames import local_vertical
from lzeebe.derivation.symbols import ModelDescription
from lzeebe.runtime.modes import boom_mode


@pytest.fixture(scope="module")
def s():
    return ModelDescription(3).symbols


def test_tidal_potential_is_the_direct_integral_of_the_tidal_integrand(s):
    """−(Ω²/2)∫(3(ℓ_a·R)² − R·R)dm over the booms integrated directly, plus the hub's, equals
    the second-moment form the derivation uses."""
    la = local_vertical(s.dcm)
    direct = sum(
        integrate_over_boom(
            3 * (la.T * boom_position(bm))[0] ** 2 - (boom_position(bm).T * boom_position(bm))[0],
            bm,
        )
        for bm in s.booms
    )
    j_hub = hub_inertia(s)
    s_hub = j_hub.trace() / 2 * sp.eye(3) - j_hub
    direct += 3 * (la.T * s_hub * la)[0] - s_hub.trace()
    v_g = -s.glob("eps_G") * s.glob("Omega") ** 2 / 2 * direct
    assert sp.expand(gravity.gravity_potential(s) - v_g) == 0


def test_second_moment_and_inertia_are_one_mass_distribution(s):
    """[J] = tr[S]·1 − [S] for the deformed spacecraft (the hub's S comes from its inertia)."""
    big_s = gravity.second_moment(s)
    assert (inertia_matrix(s) - (big_s.trace() * sp.eye(3) - big_s)).expand() == sp.zeros(3, 3)


def test_axial_load_factor_is_the_acceleration_along_the_boom(s):
    """a_i x is the e_i component of the centrifugal plus tidal acceleration at x e_i, checked
    numerically at a random state, rotation and boom direction."""
    rng = np.random.default_rng(4)
    bm = s.booms[1]
    vals = {bm.beta: rng.uniform(0, 6), bm.gamma: rng.uniform(-1.5, 1.5)}
    vals.update(zip(s.omega, rng.normal(size=3), strict=True))
    ell = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    vals.update({s.dcm[r, c]: ell[r, c] for r in range(3) for c in range(3)})
    vals[s.glob("Omega")] = 0.7
    a = float(continuum.axial_load_factor(s, bm).xreplace(vals))
    w = np.array([vals[x] for x in s.omega])
    b, g = vals[bm.beta], vals[bm.gamma]
    e = np.array([np.cos(g) * np.cos(b), np.cos(g) * np.sin(b), np.sin(g)])
    x = 3.0
    acc = -np.cross(w, np.cross(w, x * e)) + 0.49 * (3 * (ell[:, 0] @ (x * e)) * ell[:, 0] - x * e)
    assert a * x == pytest.approx(acc @ e, rel=1e-12)


def test_modal_integrals_of_the_nominal_boom_by_quadrature():
    """k = ∫EIφ''²dx = ω², G = ∫[ρ(ℓ²−x²)/2 + Mℓ]φ'²dx and ∫ρφ²dx = 1 − Mφ(ℓ)², the integrals
    the derivation reduces V_EL and F to, against the runtime's mode by Gauss quadrature."""
    length, rho, ei, tip = 25.0, 0.04, 5.0, 1.5
    mode = boom_mode(length, rho, ei, tip, 0.0)
    xg, wg = np.polynomial.legendre.leggauss(60)
    x = 0.5 * length * (xg + 1)
    w = 0.5 * length * wg
    assert np.sum(w * ei * mode.d2phi(x) ** 2) == pytest.approx(mode.k, rel=1e-10)
    assert mode.k == pytest.approx(mode.omega_rad_s**2, rel=1e-10)
    g = np.sum(w * (rho * (length**2 - x**2) / 2 + tip * length) * mode.dphi(x) ** 2)
    assert g == pytest.approx(mode.G, rel=1e-10)
    norm = np.sum(w * rho * mode.phi(x) ** 2)
    assert norm == pytest.approx(1 - tip * mode.phi_tip**2, rel=1e-10)


def test_a_term_that_is_no_modal_integral_is_refused(s):
    bm = s.booms[0]
    c = continuum.boom_continuum(bm)
    with pytest.raises(ValueError, match="not one modal integral"):
        continuum.reduce_to_modal(c.EI * c.phi(continuum.X) ** 3 * bm.qv**2, bm, [bm.qv])
