"""Tests for lzeebe.runtime.ephemeris: the cylindrical shadow of Eqs. (77)-(79)."""

import numpy as np
import pytest

from lzeebe.runtime.ephemeris import (
    EARTH_SUN_RATE_RAD_S,
    OrbitGeometry,
    in_shadow,
    orbit_to_inertial,
    shadow_function,
    shadow_intervals,
    spacecraft_position,
    sun_direction,
    sunlit_fraction,
    switch_times,
)

RE = 6378137.0
R = RE + 750e3
OMEGA = np.sqrt(3.986004418e14 / R**3)
ALPHA = np.deg2rad(23.44)
D = np.deg2rad
# equations.md section 8: (lambda_E0, lambda_N, psi0, i) in degrees; 2B has the geometry of 1.
CASES = {"1": (0.0, 0.0, 0.0, 60.0), "2B": (0.0, 0.0, 0.0, 60.0), "2A": (90.0, 180.0, 0.0, 66.5)}


def geometry(case, sun_rate=EARTH_SUN_RATE_RAD_S):
    lam_e, lam_n, psi0, inc = CASES[case]
    return OrbitGeometry(R, OMEGA, D(inc), D(lam_n), D(psi0), D(lam_e), ALPHA, sun_rate)


def raw_position(g, t):
    """R_C from the sheet's matrices (2), (4), (6), written out independently of the module."""
    ca, sa = np.cos(g.obliquity_rad), np.sin(g.obliquity_rad)
    cn, sn = np.cos(g.node_rad), np.sin(g.node_rad)
    ci, si = np.cos(g.inclination_rad), np.sin(g.inclination_rad)
    r_alpha = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    r_node = np.array([[cn, sn, 0], [-sn, cn, 0], [0, 0, 1]])
    r_inc = np.array([[1, 0, 0], [0, ci, si], [0, -si, ci]])
    psi = g.latitude_argument0_rad + g.rate_rad_s * np.asarray(t, float)
    u = np.stack([np.cos(psi), np.sin(psi), 0 * psi], axis=-1)
    return g.radius_m * u @ (r_alpha.T @ r_node.T @ r_inc.T).T


def raw_shadow(g, t):
    """Condition (78) directly: s . R_C > 0 and |s x R_C| < r_e."""
    lam = g.sun_longitude0_rad + g.sun_rate_rad_s * np.asarray(t, float)
    s = np.stack([np.cos(lam), np.sin(lam), 0 * lam], axis=-1)
    r = raw_position(g, t)
    perp = np.linalg.norm(np.cross(s, r), axis=-1)
    return (np.sum(s * r, axis=-1) > 0) & (perp < g.earth_radius_m)


def eq79a(lam_e, lam_n, psi, inc, alpha):
    """The sheet's explicit (79a) left-hand side (divided by R_c)."""
    return (
        np.cos(lam_e) * (np.cos(psi) * np.cos(lam_n) - np.sin(psi) * np.cos(inc) * np.sin(lam_n))
        + np.sin(lam_e)
        * np.cos(alpha)
        * (np.cos(psi) * np.sin(lam_n) + np.sin(psi) * np.cos(inc) * np.cos(lam_n))
        + np.sin(lam_e) * np.sin(alpha) * np.sin(psi) * np.sin(inc)
    )


def geometry_with_beta(beta, inc=1.4, lam_n=1.6, psi0=0.2):
    """Fixed Sun at angle beta to the orbit plane (s . c_hat = sin beta)."""
    n = orbit_to_inertial(OrbitGeometry(R, OMEGA, inc, lam_n, psi0, 0.0, ALPHA, 0.0))[:, 2]
    lam_e = np.arctan2(n[1], n[0]) + np.arccos(np.sin(beta) / np.hypot(n[0], n[1]))
    g = OrbitGeometry(R, OMEGA, inc, lam_n, psi0, lam_e, ALPHA, 0.0)
    assert np.sin(beta) == pytest.approx(sun_direction(g, 0.0) @ n, abs=1e-15)
    return g


def test_position_matches_sheet_and_79a_agrees_with_78():
    rng = np.random.default_rng(0)
    for _ in range(50):
        lam_e, lam_n, psi0, inc, alpha = rng.uniform(-np.pi, np.pi, 5)
        g = OrbitGeometry(R, OMEGA, inc, lam_n, psi0, lam_e, alpha, 0.0)
        t = rng.uniform(0, 1e4, 7)
        r = spacecraft_position(g, t)
        np.testing.assert_allclose(r, raw_position(g, t), rtol=0, atol=1e-6)
        np.testing.assert_allclose(np.linalg.norm(r, axis=1), R, rtol=1e-14)
        dot = np.sum(sun_direction(g, t) * r, axis=1) / R
        psi = psi0 + OMEGA * t
        np.testing.assert_allclose(dot, eq79a(lam_e, lam_n, psi, inc, alpha), atol=1e-13)
    assert spacecraft_position(g, 1.0).shape == (3,)


def test_obliquity_sign_is_physical():
    # North pole Z' = (0, sin a, cos a) in ecliptic components; at lambda_E = 270 deg (Sun at
    # ecliptic longitude 90 deg seen from the Earth) the Sun's declination is +alpha.
    g = OrbitGeometry(R, OMEGA, 0.0, 0.0, 0.0, D(270.0), ALPHA, 0.0)
    pole = orbit_to_inertial(g)[:, 2]  # i = 0: orbit normal = Earth's axis
    np.testing.assert_allclose(pole, [0, np.sin(ALPHA), np.cos(ALPHA)], atol=1e-15)
    earth_to_sun = -sun_direction(g, 0.0)
    assert np.degrees(np.arcsin(earth_to_sun @ pole)) == pytest.approx(23.44, abs=1e-12)


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("sun_rate", [EARTH_SUN_RATE_RAD_S, 0.0])
def test_switches_match_brute_force_scan(case, sun_rate):
    g = geometry(case, sun_rate)
    dt, t1 = 0.1, 2.2 * g.period_s
    t = np.arange(0.0, t1, dt)
    raw = raw_shadow(g, t)
    brute = t[1:][raw[1:] != raw[:-1]] - dt / 2
    sw = switch_times(g, 0.0, t1)
    assert len(sw) == len(brute)
    np.testing.assert_allclose(sw, brute, atol=dt / 2 + 1e-9)
    assert in_shadow(g, 0.0) == bool(raw[0])


def test_case1_starts_in_shadow_and_case2a_has_none():
    g1 = geometry("1")
    assert in_shadow(g1, 0.0)  # at the ascending node, on the anti-Sun axis: mid-shadow
    ivs = shadow_intervals(g1, 0.0, g1.period_s)
    assert ivs[0][0] == 0.0 and ivs[0][1] == pytest.approx(np.arcsin(RE / R) / OMEGA, abs=1.0)
    g2 = geometry("2A")
    n = orbit_to_inertial(g2)[:, 2]
    assert np.degrees(np.arccos(n @ sun_direction(g2, 0.0))) < 0.1  # Sun normal to the orbit
    assert shadow_intervals(g2, 0.0, 20 * g2.period_s) == []
    assert not np.any(raw_shadow(g2, np.linspace(0, 20 * g2.period_s, 200001)))


def test_in_plane_duration_is_analytic():
    expected = 2 * np.arcsin(RE / R) / OMEGA
    g = geometry("1", 0.0)
    ivs = shadow_intervals(g, 0.0, 3 * g.period_s)
    full = [b - a for a, b in ivs if 0.0 < a and b < 3 * g.period_s]
    assert len(full) == 2
    np.testing.assert_allclose(full, expected, rtol=0, atol=1e-6)
    ivs = shadow_intervals(geometry_with_beta(0.0), 0.0, 2 * g.period_s)
    assert max(b - a for a, b in ivs) == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("duration", [40.0, 2.0, 0.05])
def test_grazing_arc_is_found_on_coarse_grid(duration):
    # Short arc of half-angle u: cos beta = sqrt(R^2 - re^2) / (R cos u).
    u = OMEGA * duration / 2
    beta = np.arccos(np.sqrt(R**2 - RE**2) / (R * np.cos(u)))
    g = geometry_with_beta(beta)
    for spo in (50, 200, 400):
        ivs = shadow_intervals(g, 0.0, 2 * g.period_s, samples_per_orbit=spo)
        assert len(ivs) == 2
        for a, b in ivs:
            assert b - a == pytest.approx(duration, rel=1e-6)
            assert in_shadow(g, 0.5 * (a + b))
    beta_max = np.arccos(np.sqrt(R**2 - RE**2) / R)  # no shadow above this
    assert shadow_intervals(geometry_with_beta(beta_max + 1e-9), 0.0, 2 * g.period_s) == []


def test_random_times_and_grid_independence():
    rng = np.random.default_rng(1)
    for case in CASES:
        g = geometry(case)
        t = rng.uniform(0.0, 5 * g.period_s, 2000)
        np.testing.assert_array_equal(in_shadow(g, t), raw_shadow(g, t))
        np.testing.assert_array_equal(sunlit_fraction(g, t), 1.0 - raw_shadow(g, t))
    g = geometry("1")
    t0, t1 = 123.4, 123.4 + 7.3 * g.period_s
    ref = switch_times(g, t0, t1)
    for spo in (30, 100, 1000):
        np.testing.assert_allclose(switch_times(g, t0, t1, samples_per_orbit=spo), ref, atol=1e-7)
    ivs = shadow_intervals(g, t0, t1)
    assert all(t0 <= a < b <= t1 for a, b in ivs)
    assert all(b1 < a2 for (_, b1), (a2, _) in zip(ivs, ivs[1:], strict=False))
    assert np.all(np.diff(ref) > 0) and np.all((ref > t0) & (ref < t1))
    for a, b in ivs:
        assert in_shadow(g, 0.5 * (a + b))
        for x in (a, b):
            if t0 < x < t1:
                assert abs(shadow_function(g, x)) < 1e-6 * R**2


def test_no_shadow_and_scalars():
    assert switch_times(None, 0.0, 1e4).size == 0 and shadow_intervals(None, 0.0, 1e4) == []
    assert sunlit_fraction(None, 3.0) == 1.0 and in_shadow(None, [1.0, 2.0]).tolist() == [0, 0]
    g = geometry("1")
    assert sunlit_fraction(g, 0.0) == 0.0 and isinstance(shadow_function(g, 0.0), float)
    assert sunlit_fraction(g, g.period_s / 2) == 1.0
