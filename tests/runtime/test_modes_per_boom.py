"""Runs with more than one bending mode per boom (model.modes_per_boom, generated/booms3m2)."""

import numpy as np
import pytest

import lzeebe

TWO = ["model.modes_per_boom=2"]
ZEROS12 = "[" + ", ".join(["0.0"] * 12) + "]"
CONSERVATIVE = [
    "environment.radiation=false",
    "environment.damping=false",
    "environment.axial_stiffening=false",
]


def run(name, overrides):
    """The run's table (a DataFrame) and summary."""
    r = lzeebe.simulate(lzeebe.load_scenario(name, overrides))
    assert r.finished
    return r.table, r.summary


def test_jacobi_integral_is_conserved_with_two_modes():
    """With radiation, damping and the axial-force term off, h = T2 − T0 + V is constant (§9),
    here with both modes of every boom excited and the body tumbling."""
    q0 = [0.1, -0.05, -0.1, 0.02, 0.2, 0.03, 0.05, -0.01, -0.2, 0.04, 0.1, 0.02]
    r, _ = run(
        "case2b",
        [
            *TWO,
            *CONSERVATIVE,
            'initial.frame="orbital"',
            "initial.theta_rate_deg_s=[0.05, 0.1, 0.2]",
            f"initial.q={q0}",
            f"initial.q_rate={ZEROS12}",
            "run.rtol=1e-11",
            "run.atol=1e-13",
            "run.orbits=0.5",
        ],
    )
    h = r["jacobi_J"].to_numpy()
    drift = np.max(np.abs(h - h[0])) / abs(h[0])
    assert drift < 1e-8, drift
    assert np.ptp(r["q2"]) > 1e-3 and np.ptp(r["q8"]) > 1e-3  # the second modes move
    assert len([c for c in r.columns if c.startswith("q") and not c.endswith("rate")]) == 12


def test_tip_deflection_goes_into_the_first_mode():
    tips = "initial.tip_deflection_m=[0.1, 0, 0, 0.2, 0, 0]"
    sc = lzeebe.load_scenario("case2a", [*TWO, tips, f"initial.q_rate={ZEROS12}"])
    craft = lzeebe.Spacecraft.from_scenario(sc)
    model = lzeebe.load_model(3, "quaternion", modes=2)
    euler = lzeebe.load_model(3, "euler", keys=["dcm", "jac_f_x"], modes=2)
    q = lzeebe.initial_state(craft, model, euler)[model.layout.q]
    phi = craft.modes[0].phi_tip
    expected = np.zeros(12)
    expected[0], expected[6] = 0.1 / phi, 0.2 / phi  # boom 1 v mode 1; boom 2 w mode 1
    np.testing.assert_allclose(q, expected, rtol=1e-15)
    tips = np.array(
        model.call(
            "tips",
            np.r_[np.zeros(12), [0, 0, 0], q, [1, 0, 0, 0]],
            craft.parameter_vector(model.parameters),
        )[1]
    )
    np.testing.assert_allclose(tips.T.ravel(), [0.1, 0, 0, 0.2, 0, 0], atol=1e-15)


def test_case2a_with_two_modes_stays_close_to_one():
    """The second mode is 12 times stiffer: Case 2A's tip motion barely changes (a truncation
    check, not a proof of convergence)."""
    one, _ = run("case2a", ["run.orbits=1"])
    two, _ = run(
        "case2a", [*TWO, "run.orbits=1", f"initial.q={ZEROS12}", f"initial.q_rate={ZEROS12}"]
    )
    for col in ("tip_v2_m", "tip_v3_m"):
        a, b = np.ptp(one[col]), np.ptp(two[col])
        assert b == pytest.approx(a, rel=2e-2), col
    np.testing.assert_allclose(two["theta1_rad"], one["theta1_rad"], atol=2e-4)


def test_a_missing_model_names_the_command_that_makes_it():
    with pytest.raises(lzeebe.ModelError, match=r"lzeebe derive --booms 3 --modes 3"):
        lzeebe.load_model(3, "quaternion", modes=3)
    sc = lzeebe.load_scenario(
        "case1",
        [
            "model.modes_per_boom=3",
            "initial.tip_deflection_m=[0,0,0,0,0,0]",
            "initial.q_rate=" + "[" + ", ".join(["0"] * 18) + "]",
        ],
    )
    with pytest.raises(lzeebe.ModelError, match="--modes 3"):
        lzeebe.simulate(sc)
