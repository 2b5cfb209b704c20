"""Tests for lzeebe.runtime.spacecraft: SI parameter values, attitude conversions, initial state."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from lzeebe.runtime.attitude import euler_from_dcm, quaternion_from_dcm
from lzeebe.runtime.initial import initial_state
from lzeebe.runtime.loader import ModelError, load_model
from lzeebe.runtime.scenario import load_scenario
from lzeebe.runtime.spacecraft import SIDEREAL_YEAR_S, Spacecraft

REPO = Path(__file__).resolve().parents[2]
CASE1 = REPO / "scenarios" / "case1.toml"

# equations.md section 7, one boom of the nominal set
REF = {
    "beta_l": 1.146443,
    "omega": 0.0235115,
    "phi_tip": 0.758626,
    "b": 33.6879,
    "J": 1145.833,
    "k": 5.5279e-4,
    "G": 1.19822,
    "tip_ratio": 0.136731,  # 1 − M φ(ℓ)²
}


@pytest.fixture(scope="module")
def euler_model():
    return load_model(3, "euler", backend="serialized")


@pytest.fixture(scope="module")
def quaternion_model():
    return load_model(3, "quaternion", backend="serialized")


def eq10(theta) -> np.ndarray:
    """[ℓ] of equations.md Eq. (10), written out independently of the generated code."""
    s1, s2, s3 = np.sin(theta)
    c1, c2, c3 = np.cos(theta)
    return np.array(
        [
            [c2 * c3 - s1 * s2 * s3, c1 * s3, -s2 * c3 - s1 * c2 * s3],
            [-c2 * s3 - s1 * s2 * c3, c1 * c3, s2 * s3 - s1 * c2 * c3],
            [c1 * s2, s1, c1 * c2],
        ]
    )


def dcm_of_theta(model, theta) -> np.ndarray:
    x = np.zeros(model.nx)
    x[-3:] = theta
    return model.call("dcm", x)


def dcm_of_quaternion(model, e) -> np.ndarray:
    x = np.zeros(model.nx)
    x[-4:] = e
    return model.call("dcm", x)


def random_thetas(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack(
        [
            rng.uniform(-np.radians(80), np.radians(80), n),
            rng.uniform(-np.pi, np.pi, n),
            rng.uniform(-np.pi, np.pi, n),
        ]
    )


# --------------------------------------------------------------------------------------------
# Parameter values
# --------------------------------------------------------------------------------------------


def test_parameter_vector_of_case1_has_the_si_values(quaternion_model):
    craft = Spacecraft.from_scenario(load_scenario(CASE1))
    names = quaternion_model.parameters
    vec = craft.parameter_vector(names)
    assert vec.shape == (len(names),) and np.all(np.isfinite(vec))
    v = dict(zip(names, vec, strict=True))

    mu, radius = 3.986004418e14, 6378137.0 + 750e3
    assert craft.orbit_radius_m == radius
    assert v["Omega"] == pytest.approx(math.sqrt(mu / radius**3), rel=1e-14)
    assert v["Omega"] == pytest.approx(1.04907e-3, rel=1e-5)
    assert craft.orbital_period_s == pytest.approx(2 * math.pi / v["Omega"], rel=1e-14)
    assert v["n_E"] == pytest.approx(2 * math.pi / SIDEREAL_YEAR_S, rel=1e-14)
    assert v["n_E"] == pytest.approx(1.99099e-7, rel=1e-5)
    assert v["I_c"] == pytest.approx(1358 / 299792458, rel=1e-15)
    assert v["incl"] == pytest.approx(math.radians(60.0), rel=1e-15)
    assert v["alpha"] == pytest.approx(math.radians(23.44), rel=1e-15)
    assert v["psi0"] == v["lambda_N"] == v["lambda_E0"] == 0.0
    assert v["eps_G"] == 1.0 and v["eps_A"] == 1.0
    hub = [v[k] for k in ("Jxxo", "Jyyo", "Jzzo", "Jxyo", "Jxzo", "Jyzo")]
    assert hub == [8.0, 8.0, 12.0, 0.0, 0.0, 0.0]

    for i, (beta, crd) in enumerate([(0.0, 0.1), (2 * math.pi / 3, 0.5), (4 * math.pi / 3, 0.9)]):
        n = i + 1
        assert v[f"beta{n}"] == pytest.approx(beta, rel=1e-15, abs=1e-15)
        assert v[f"ltip{n}"] == 25.0
        assert v[f"rb{n}"] == 1.5
        assert v[f"crd{n}"] == crd
        assert v[f"phi{n}"] == pytest.approx(REF["phi_tip"], rel=2e-6)
        assert v[f"b{n}"] == pytest.approx(REF["b"], rel=2e-6)
        assert v[f"J{n}"] == pytest.approx(REF["J"], rel=1e-6)
        assert v[f"J{n}"] == pytest.approx(0.04 * 25**3 / 3 + 1.5 * 25**2, rel=1e-12)
        assert v[f"k{n}"] == pytest.approx(REF["k"], rel=2e-5)
        assert v[f"G{n}"] == pytest.approx(REF["G"], rel=5e-6)
        mode = craft.modes[i]
        assert v[f"k{n}"] == pytest.approx(mode.omega_rad_s**2, rel=1e-12)
        # Eq. (88): C = 2 ζ ω (1 − M φ(ℓ)²), ζ = 0.01
        c_want = 2 * 0.01 * mode.omega_rad_s * (1 - 1.5 * mode.phi_tip**2)
        assert v[f"C{n}"] == pytest.approx(c_want, rel=1e-12)
        assert v[f"C{n}"] == pytest.approx(2 * 0.01 * REF["omega"] * REF["tip_ratio"], rel=1e-5)


def test_derived_json_matches_the_values_and_the_report(quaternion_model):
    craft = Spacecraft.from_scenario(load_scenario(CASE1))
    d = craft.derived_json()
    assert d["orbital_rate_rad_s"] == craft.values["Omega"]
    assert d["orbit_radius_m"] == 7128137.0
    assert len(d["booms"]) == 3
    for i, b in enumerate(d["booms"], start=1):
        assert b["beta_l"] == pytest.approx(REF["beta_l"], rel=1e-6)
        assert b["omega_rad_s"] == pytest.approx(REF["omega"], rel=1e-6)
        assert b["C"] == craft.values[f"C{i}"]
        for key in ("phi_tip", "b", "J", "k", "G"):
            want = craft.values[{"phi_tip": "phi"}.get(key, key) + str(i)]
            assert b[key] == want


def test_vector_follows_the_order_asked_for_and_refuses_unknown_names(quaternion_model):
    craft = Spacecraft.from_scenario(load_scenario(CASE1))
    names = quaternion_model.parameters
    np.testing.assert_array_equal(
        craft.parameter_vector(names[::-1]), craft.parameter_vector(names)[::-1]
    )
    with pytest.raises(ModelError, match=r"warp_factor.*lzeebe derive"):
        craft.parameter_vector([*names, "warp_factor"])


def test_damping_off_zeroes_every_C_and_nothing_else():
    on = Spacecraft.from_scenario(load_scenario(CASE1))
    off = Spacecraft.from_scenario(load_scenario(CASE1, ["environment.damping=false"]))
    for n in (1, 2, 3):
        assert on.values[f"C{n}"] > 0
        assert off.values[f"C{n}"] == 0.0
    assert [b["C"] for b in off.derived_json()["booms"]] == [0.0, 0.0, 0.0]
    rest = {k: v for k, v in on.values.items() if not k.startswith("C")}
    assert rest == {k: v for k, v in off.values.items() if not k.startswith("C")}


def test_C_is_proportional_to_the_boom_damping_ratio():
    base = Spacecraft.from_scenario(load_scenario(CASE1))
    more = Spacecraft.from_scenario(load_scenario(CASE1, ["booms[2].damping_ratio=0.05"]))
    assert more.values["C2"] == pytest.approx(5 * base.values["C2"], rel=1e-12)
    assert more.values["C1"] == base.values["C1"] and more.values["C3"] == base.values["C3"]


def test_switches_become_zero_one_factors():
    craft = Spacecraft.from_scenario(
        load_scenario(
            CASE1, ["environment.gravity_gradient=false", "environment.axial_stiffening=false"]
        )
    )
    assert craft.values["eps_G"] == 0.0 and craft.values["eps_A"] == 0.0
    still = Spacecraft.from_scenario(load_scenario(CASE1, ["orbit.sun_motion=false"]))
    assert still.values["n_E"] == 0.0


def test_spacecraft_is_frozen_and_its_geometry_is_its_values():
    sc = load_scenario(CASE1, ["orbit.node_deg=15", "orbit.latitude_argument_deg=30"])
    craft = Spacecraft.from_scenario(sc)
    assert craft.scenario is sc and craft.n_booms == 3 == len(craft.modes)
    with pytest.raises(dataclasses.FrozenInstanceError):
        craft.orbital_rate_rad_s = 1.0
    with pytest.raises(TypeError):
        craft.values["Omega"] = 1.0  # read-only mapping
    g, v = craft.geometry, craft.values
    assert g.radius_m == craft.orbit_radius_m == sc.orbit.orbit_radius_m
    assert g.rate_rad_s == v["Omega"] == craft.orbital_rate_rad_s == sc.orbit.orbital_rate_rad_s
    assert (g.inclination_rad, g.node_rad, g.latitude_argument0_rad) == (
        v["incl"],
        v["lambda_N"],
        v["psi0"],
    )
    assert g.node_rad == pytest.approx(math.radians(15)) and v["psi0"] == math.radians(30)
    assert (g.sun_longitude0_rad, g.obliquity_rad, g.sun_rate_rad_s) == (
        v["lambda_E0"],
        v["alpha"],
        v["n_E"],
    )
    assert g.earth_radius_m == sc.orbit.earth_radius_m
    assert craft.orbital_period_s == pytest.approx(sc.orbit.period_s, rel=1e-15)


def test_radius_m_gives_the_same_spacecraft_as_the_same_altitude():
    by_altitude = Spacecraft.from_scenario(load_scenario(CASE1))
    sc = load_scenario(CASE1, ["orbit.radius_m=7128137.0"])
    assert sc.orbit.altitude_m is None and sc.orbit.radius_m == 7128137.0
    by_radius = Spacecraft.from_scenario(sc)
    assert by_radius.orbit_radius_m == by_altitude.orbit_radius_m == 7128137.0
    assert dict(by_radius.values) == dict(by_altitude.values)


# --------------------------------------------------------------------------------------------
# Attitude conversions
# --------------------------------------------------------------------------------------------


def test_generated_euler_dcm_is_eq10(euler_model):
    for theta in random_thetas(50, seed=1):
        np.testing.assert_allclose(dcm_of_theta(euler_model, theta), eq10(theta), atol=1e-15)


def test_quaternion_from_dcm_reproduces_the_dcm(euler_model, quaternion_model):
    thetas = random_thetas(400, seed=2)
    branches = set()
    for theta in thetas:
        ell = dcm_of_theta(euler_model, theta)
        e = quaternion_from_dcm(ell)
        assert e.shape == (4,)
        assert np.linalg.norm(e) == pytest.approx(1.0, abs=1e-14)
        assert e[0] >= 0.0
        np.testing.assert_allclose(dcm_of_quaternion(quaternion_model, e), ell, atol=1e-13)
        # (e0² − ē·ē)1 + 2ēēᵀ − 2e0[ẽ], the docstring's convention, evaluated here
        e0, eb = e[0], e[1:]
        skew = np.array([[0, -eb[2], eb[1]], [eb[2], 0, -eb[0]], [-eb[1], eb[0], 0]])
        formula = (e0**2 - eb @ eb) * np.eye(3) + 2 * np.outer(eb, eb) - 2 * e0 * skew
        np.testing.assert_allclose(formula, ell, atol=1e-13)
        tr = np.trace(ell)
        branches.add(int(np.argmax([1 + tr, *(1 + 2 * ell[k, k] - tr for k in range(3))])))
    assert branches == {0, 1, 2, 3}  # every branch of Shepperd's method was exercised


def test_quaternion_from_dcm_of_identity_and_half_turns():
    np.testing.assert_allclose(quaternion_from_dcm(np.eye(3)), [1, 0, 0, 0], atol=1e-15)
    for k in range(3):  # a half turn about each axis: e0 = 0, one unit component
        ell = -np.eye(3)
        ell[k, k] = 1.0
        e = quaternion_from_dcm(ell)
        want = np.zeros(4)
        want[k + 1] = 1.0
        np.testing.assert_allclose(np.abs(e), want, atol=1e-15)


def test_euler_from_dcm_inverts_eq10(euler_model):
    thetas = random_thetas(200, seed=3)
    ells = np.array([dcm_of_theta(euler_model, th) for th in thetas])
    for th, ell in zip(thetas, ells, strict=True):
        np.testing.assert_allclose(euler_from_dcm(ell), th, atol=1e-12)
    np.testing.assert_allclose(euler_from_dcm(ells), thetas, atol=1e-12)  # stacked (n, 3, 3)
    assert euler_from_dcm(ells).shape == (200, 3)


def test_euler_quaternion_euler_round_trip(euler_model, quaternion_model):
    for th in random_thetas(100, seed=4):
        e = quaternion_from_dcm(dcm_of_theta(euler_model, th))
        back = euler_from_dcm(dcm_of_quaternion(quaternion_model, e))
        np.testing.assert_allclose(back, th, atol=1e-12)


# --------------------------------------------------------------------------------------------
# Initial state
# --------------------------------------------------------------------------------------------


def test_tip_deflection_initial_values_become_q_over_phi(euler_model, quaternion_model):
    tips = [0.1, -0.2, 0.3, 0.05, -0.1, 0.2]
    sc = load_scenario(CASE1, [f"initial.tip_deflection_m={tips}"])
    assert sc.initial.q is None and sc.initial.tip_deflection_m == tuple(tips)
    assert "q" not in sc.to_dict()["initial"]
    craft = Spacecraft.from_scenario(sc)
    phi = np.repeat([m.phi_tip for m in craft.modes], 2)
    for model in (quaternion_model, euler_model):
        x0 = initial_state(craft, model, euler_model)
        q0 = x0[9:15]  # states p1..p6, ω, q1..q6, attitude
        assert model.states[9:15] == [f"q{k}" for k in range(1, 7)]
        np.testing.assert_allclose(q0, np.array(tips) / phi, rtol=1e-15)
        # and the generated tip function gives the deflections back
        _, defl = model.call("tips", x0, craft.parameter_vector(model.parameters))
        np.testing.assert_allclose(defl.T.ravel(), tips, rtol=1e-14)


def test_q_initial_values_are_taken_as_they_are(euler_model, quaternion_model):
    q = [0.1, -0.1, 0.2, 0.05, -0.2, 0.1]
    craft = Spacecraft.from_scenario(load_scenario(CASE1, [f"initial.q={q}"]))
    x0 = initial_state(craft, quaternion_model, euler_model)
    np.testing.assert_array_equal(x0[9:15], q)


def test_initial_state_in_orbital_frame_gives_the_asked_theta_rates(euler_model, quaternion_model):
    rates = [0.05, -0.1, 0.2]
    theta = [10.0, -20.0, 30.0]
    sc = load_scenario(
        CASE1,
        [
            'initial.frame="orbital"',
            f"initial.theta_deg={theta}",
            f"initial.theta_rate_deg_s={rates}",
        ],
    )
    craft = Spacecraft.from_scenario(sc)
    pvec = craft.parameter_vector(euler_model.parameters)
    x0e = initial_state(craft, euler_model, euler_model)
    np.testing.assert_allclose(x0e[-3:], np.radians(theta), rtol=1e-15)
    # θ̇ from the generated f of the Euler form (its last three rows) are the rates asked for
    thdot = euler_model.call("f", x0e, 0.0, pvec, 0.0).ravel()[-3:]
    np.testing.assert_allclose(thdot, np.radians(rates), rtol=1e-12, atol=1e-16)
    x0q = initial_state(craft, quaternion_model, euler_model)
    np.testing.assert_allclose(x0q[:15], x0e[:15], rtol=1e-15)
    ell = dcm_of_quaternion(quaternion_model, x0q[-4:])
    np.testing.assert_allclose(ell, eq10(np.radians(theta)), atol=1e-14)
    # inertial frame: ω = 0 at t = 0
    x0i = initial_state(
        Spacecraft.from_scenario(load_scenario(CASE1)), quaternion_model, euler_model
    )
    assert not np.any(x0i[6:9])


def test_inertial_frame_omega_is_taken_in_body_axes_and_agrees_with_orbital_rates(
    euler_model, quaternion_model
):
    theta, w = [10.0, -20.0, 30.0], [0.3, -0.2, 0.5]
    sc = load_scenario(
        CASE1,
        ['initial.frame="inertial"', f"initial.theta_deg={theta}", f"initial.omega_deg_s={w}"],
    )
    craft = Spacecraft.from_scenario(sc)
    x0e = initial_state(craft, euler_model, euler_model)
    x0q = initial_state(craft, quaternion_model, euler_model)
    for x0 in (x0e, x0q):
        np.testing.assert_allclose(x0[6:9], np.radians(w), rtol=1e-15)
    np.testing.assert_allclose(x0e[-3:], np.radians(theta), rtol=1e-15)
    # the same motion given as θ̇ in the orbital frame gives back the same ω
    pvec = craft.parameter_vector(euler_model.parameters)
    thdot = euler_model.call("f", x0e, 0.0, pvec, 0.0).ravel()[-3:]
    rates = np.degrees(thdot).tolist()
    orbital = load_scenario(
        CASE1,
        [
            'initial.frame="orbital"',
            f"initial.theta_deg={theta}",
            f"initial.theta_rate_deg_s={rates}",
        ],
    )
    x0o = initial_state(Spacecraft.from_scenario(orbital), quaternion_model, euler_model)
    np.testing.assert_allclose(x0o[6:9], np.radians(w), rtol=1e-12)
    np.testing.assert_allclose(x0o, x0q, rtol=1e-12, atol=1e-15)
