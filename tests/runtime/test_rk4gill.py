"""Tests for lzeebe.runtime.rk4gill: Runge-Kutta-Gill with step-doubling error control."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lzeebe.runtime.rk4gill import gill_step, integrate


def pendulum(t, y):
    return np.array([y[1], -np.sin(y[0])])


def oscillator(t, y):
    return np.array([y[1], -y[0]])


def test_gill_step_is_fourth_order_taylor_for_exponential():
    for h in (0.5, 0.1, 0.01):
        y1 = gill_step(lambda t, y: y, 0.0, np.array([1.0]), h)
        taylor = 1 + h + h**2 / 2 + h**3 / 6 + h**4 / 24
        assert y1[0] == pytest.approx(taylor, rel=1e-15, abs=0)
        assert abs(y1[0] - np.exp(h)) == pytest.approx(h**5 / 120, rel=h)
    # quadrature y' = t^3 is exact (Simpson)
    assert gill_step(lambda t, y: np.array([t**3]), 1.0, np.zeros(1), 2.0)[0] == pytest.approx(20.0)


def test_fixed_step_convergence_slope_is_four():
    T, y0 = 10.0, np.array([1.0, 0.0])
    ref = solve_ivp(pendulum, (0, T), y0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    hs, errs = [], []
    for n in (80, 160, 320, 640, 1280):
        r = integrate(pendulum, [0.0, T], y0, h0=T / n, adaptive=False)
        assert r.finished and r.steps == n and r.rhs_evaluations == 4 * n
        hs.append(T / n)
        errs.append(np.max(np.abs(r.y[-1] - ref)))
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert abs(slope - 4.0) < 0.2, slope


@pytest.mark.parametrize("tol", [1e-6, 1e-9])
def test_adaptive_meets_tolerance_and_counts(tol):
    # the control is per step, so the global error grows with the span: keep it a quarter period
    t_out = np.linspace(0.0, np.pi / 2, 5)
    r = integrate(oscillator, t_out, [1.0, 0.0], h0=1.5, rtol=tol, atol=tol)
    assert r.finished and r.message is None
    np.testing.assert_array_equal(r.t, t_out)
    exact = np.column_stack([np.cos(t_out), -np.sin(t_out)])
    assert np.max(np.abs(r.y - exact)) < 10 * tol
    assert r.rejected > 0  # h0 = 1.5 is far too large at these tolerances
    assert r.rhs_evaluations == 12 * (r.steps + r.rejected)


def test_h_max_is_respected():
    times = []

    def f(t, y):
        times.append(t)
        return -y

    r = integrate(f, [0.0, 1.0], [1.0], h0=0.01, rtol=1e-3, atol=1e-3, h_max=0.1)
    assert r.finished and r.steps >= 10
    assert np.max(np.diff(times[::12])) <= 0.1 + 1e-15  # starts of the doubled steps


def test_outputs_are_hit_exactly_and_callback_sees_them():
    t_out = np.array([0.0, 0.1, 1 / 3, 0.35, 1.0, np.pi])
    for adaptive in (True, False):
        seen = []

        def cb(t, y, seen=seen):
            seen.append((t, y.copy()))

        r = integrate(oscillator, t_out, [1.0, 0.0], h0=0.07, adaptive=adaptive, callback=cb)
        np.testing.assert_array_equal(r.t, t_out)
        assert r.y.shape == (6, 2)
        np.testing.assert_array_equal([s[0] for s in seen], t_out)
        np.testing.assert_array_equal(np.array([s[1] for s in seen]), r.y)


@pytest.mark.parametrize("adaptive", [True, False])
def test_breakpoints_are_honoured(adaptive):
    b = 1.7
    times = []

    def f(t, y):
        times.append(t)
        return np.array([1.0 if t < b else -2.0])

    r = integrate(f, [0.0, 1.0, 3.0], [0.0], h0=0.3, adaptive=adaptive, breakpoints=[b, 5.0])
    assert r.finished
    assert r.y[-1, 0] == pytest.approx(b - 2 * (3.0 - b), abs=1e-13)
    assert r.y[1, 0] == pytest.approx(1.0, abs=1e-14)
    group = 12 if adaptive else 4  # evaluations per (doubled) step
    assert len(times) % group == 0
    for g in np.reshape(times, (-1, group)):
        assert np.all(g < b) or np.all(g >= b), g


def test_should_stop_returns_partial_results():
    t_out = np.linspace(0.0, 1.0, 11)
    calls = []

    def stop():
        calls.append(1)
        return "user stop" if len(calls) == 3 else None

    r = integrate(oscillator, t_out, [1.0, 0.0], h0=0.05, should_stop=stop)
    assert not r.finished and r.message == "user stop"
    np.testing.assert_array_equal(r.t, t_out[:3])
    assert r.y.shape == (3, 2)


@pytest.mark.parametrize("adaptive", [True, False])
def test_nan_stops_cleanly(adaptive):
    def f(t, y):
        return np.array([np.nan if t > 0.55 else 1.0])

    r = integrate(f, np.linspace(0, 1, 5), [0.0], h0=0.1, adaptive=adaptive)
    assert not r.finished and "non-finite" in r.message and "t=" in r.message
    assert 0.5 <= r.t[-1] <= 0.55 and np.all(np.isfinite(r.y))
    np.testing.assert_array_equal(r.t[:3], [0.0, 0.25, 0.5])
    assert r.y[-1, 0] == pytest.approx(r.t[-1])


def test_blow_up_stops_cleanly():
    # y' = y^2, y(0) = 1 blows up at t = 1
    r = integrate(lambda t, y: y**2, [0.0, 2.0], [1.0], h0=0.1, rtol=1e-8, atol=1e-8)
    assert not r.finished and ("underflow" in r.message or "non-finite" in r.message)
    assert r.t[-1] == pytest.approx(1.0, abs=1e-6) and np.all(np.isfinite(r.y))
