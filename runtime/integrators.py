"""The integrator interface, what an integration returns, and the RK4-Gill driver.

An integrator is any object with ``integrate(model, p, x0, schedule, progress=None)`` returning
an :class:`Integration`: the states at the schedule's output instants, in order, as far as the
run got. Two are provided: :class:`~.cvodes.Cvodes` (the default) and :class:`RK4Gill`, the
report's method, adaptive or with a fixed step. Integration trouble never raises: the result says
why it stopped, and keeps every instant reached. Ctrl-C (KeyboardInterrupt) is caught the same
way.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from . import rk4gill
from .loader import Model
from .scenario import EULER_LIMIT_DEG
from .schedule import SunlitSchedule

__all__ = [
    "EULER_LIMIT_RAD",
    "Integration",
    "Integrator",
    "RK4Gill",
    "euler_limit_message",
]

EULER_LIMIT_RAD = math.radians(EULER_LIMIT_DEG)
EULER_CHECK_S = 5.0  # the Euler form is checked against EULER_LIMIT_RAD at least this often

Progress = Callable[[float], None]


@dataclass(frozen=True, eq=False)
class Integration:
    """States at the output instants reached: ``t`` (n,), ``x`` (n, nx), ``nu`` (n,)."""

    t: np.ndarray
    x: np.ndarray
    nu: np.ndarray
    finished: bool
    stopped_reason: str | None
    steps: int = 0
    rhs_evaluations: int = 0
    wall_s: float = 0.0


class Integrator(Protocol):
    """What :func:`lzeebe.simulate` needs of an integrator."""

    name: str

    def integrate(
        self,
        model: Model,
        p: np.ndarray,
        x0: np.ndarray,
        schedule: SunlitSchedule,
        progress: Progress | None = None,
    ) -> Integration: ...


def euler_limit_message(theta1: float, t: float) -> str:
    return (
        f"|θ1| reached {math.degrees(abs(theta1)):.1f}° at t = {t:.6g} s: the Euler form is "
        'singular at ±90°; use [run] attitude = "quaternion" for tumbling runs'
    )


def interrupted_message(t: float) -> str:
    return f"interrupted by the user (Ctrl-C) after t = {t:.6g} s"


@dataclass(frozen=True)
class RK4Gill:
    """The report's Runge–Kutta–Gill (runtime/rk4gill.py): with step doubling against
    ``rtol``/``atol`` from the step ``step_s`` (``adaptive=True``), or at the fixed step
    ``step_s``. Lands on every output instant and shadow switch; calls the compiled f through
    ctypes when the model is compiled.

    >>> sc = lzeebe.load_scenario("case2b", ["run.duration_s=60"])
    >>> run = lzeebe.simulate(sc, integrator=lzeebe.RK4Gill(step_s=0.5, adaptive=False))
    >>> run.summary["steps"], run.summary["rhs_evaluations"]          # 4 evaluations a step
    (120, 480)
    """

    rtol: float = 1e-9
    atol: float = 1e-12
    step_s: float = 1.0
    adaptive: bool = True
    name: str = "rk4-gill"

    def integrate(self, model, p, x0, schedule, progress=None) -> Integration:
        f = model.evaluator("f")
        nu = schedule.nu
        att = model.layout.attitude
        euler = model.form == "euler"

        def rhs(t, y):
            return f(y, t, p, nu(t))

        rows: list[tuple[float, np.ndarray]] = []
        stopped: dict = {"reason": None}

        def callback(t, y):
            if euler and abs(y[att][0]) > EULER_LIMIT_RAD:
                stopped["reason"] = euler_limit_message(y[att][0], t)
                return
            rows.append((t, np.array(y, copy=True)))
            if progress is not None:
                progress(t)

        w0 = time.perf_counter()
        try:
            out = rk4gill.integrate(
                rhs,
                schedule.t_out,
                x0,
                h0=self.step_s,
                rtol=self.rtol,
                atol=self.atol,
                adaptive=self.adaptive,
                breakpoints=schedule.switches,
                callback=callback,
                should_stop=lambda: stopped["reason"],
            )
            steps, nfev = out.steps, out.rhs_evaluations
            reason = None if out.finished else (stopped["reason"] or out.message)
        except KeyboardInterrupt:
            steps = nfev = 0
            reason = interrupted_message(rows[-1][0])
        wall = time.perf_counter() - w0
        t = np.array([r[0] for r in rows])
        x = np.array([r[1] for r in rows]).reshape(len(rows), model.nx)
        return Integration(
            t, x, np.asarray(nu(t), dtype=float), reason is None, reason, steps, nfev, wall
        )
