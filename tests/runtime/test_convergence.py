"""Convergence on the generated model (the fast part of check 4 of docs/validation.md).

Fixed-step Runge-Kutta-Gill (``rk4gill.integrate(..., adaptive=False)``) on the generated
quaternion-form ``f`` of case 2B converges at fourth order against a tight CVODES reference, and
CVODES itself converges as its tolerance tightens. The horizon (300 s, inside the first shadow
interval) is short enough for a fast test; the full study is ``validation/validate.py``.
"""

from pathlib import Path

import numpy as np
import pytest

from lzeebe.runtime import rk4gill, shadow
from lzeebe.runtime import simulate as sim
from lzeebe.runtime.loader import load_model
from lzeebe.runtime.scenario import load_scenario
from lzeebe.runtime.spacecraft import resolve

ROOT = Path(__file__).resolve().parents[2]
CASE2B = ROOT / "scenarios" / "case2b.toml"
HORIZON_S = 300.0
OUTPUT_STEP_S = 50.0


@pytest.fixture(scope="module")
def setup():
    sc = load_scenario(CASE2B)
    res = resolve(sc)
    model = load_model(len(sc["booms"]), "quaternion")
    euler = load_model(len(sc["booms"]), "euler", keys=["dcm", "jac_f_x"])
    x0 = sim.initial_state(res, model, euler)
    t_out = np.arange(0.0, HORIZON_S + 1e-9, OUTPUT_STEP_S)
    # one orbit beyond the horizon: intervals are clipped at the end of the span asked for, and
    # a clipped exit at the horizon would wrongly light the last stage of the last step
    intervals = shadow.shadow_intervals(res.geometry, 0.0, HORIZON_S + res.orbital_period_s)
    switches = [t for a, b in intervals for t in (a, b) if 0.0 < t < HORIZON_S]
    pvec = res.vector(model.parameters)
    f = model["f"]

    def nu(t):  # shadow on [enter, exit)
        return 0.0 if any(a <= t < b for a, b in intervals) else 1.0

    def rhs(t, y):
        return np.array(f(y, t, pvec, nu(t))).ravel()

    return sc, model, x0, t_out, switches, rhs


def cvodes(sc, model, x0, t_out, rtol, atol):
    s2 = {**sc, "run": {**sc["run"], "rtol": rtol, "atol": atol}}
    r2 = resolve(s2)
    bounds, intervals = sim._segments(r2, float(t_out[-1]))
    out = sim.integrate_cvodes(r2, model, x0, t_out, bounds, intervals)
    assert out.finished, out.stopped_reason
    assert np.allclose(out.t, t_out)
    return out.x


def scaled_error(y, ref):
    scale = np.max(np.abs(ref), axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    return float(np.max(np.abs(y - ref) / scale))


@pytest.fixture(scope="module")
def reference(setup):
    sc, model, x0, t_out, _, _ = setup
    return cvodes(sc, model, x0, t_out, 1e-13, 1e-16)


def test_rk4gill_fixed_step_is_fourth_order_on_the_model(setup, reference):
    _, _, x0, t_out, switches, rhs = setup
    steps = np.array([0.25, 0.5, 1.0])
    errors = []
    for h in steps:
        out = rk4gill.integrate(rhs, t_out, x0, h0=h, adaptive=False, breakpoints=switches)
        assert out.finished, out.message
        assert out.steps == round(HORIZON_S / h)
        errors.append(scaled_error(out.y, reference))
    slope = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert slope == pytest.approx(4.0, abs=0.3), (slope, errors)
    assert errors[0] > 1e3 * scaled_error(cvodes(*setup[:3], t_out, 1e-14, 1e-17), reference)


def test_cvodes_converges_as_the_tolerance_tightens(setup, reference):
    sc, model, x0, t_out, _, _ = setup
    errors = [
        scaled_error(cvodes(sc, model, x0, t_out, rtol, rtol * 1e-3), reference)
        for rtol in (1e-6, 1e-8, 1e-10)
    ]
    assert errors[0] > errors[1] > errors[2], errors
    assert errors[2] < 1e-6, errors
