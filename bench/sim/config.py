"""What the integration benchmark sweeps (quick or full), its reference and its targets."""

from __future__ import annotations

import dataclasses

TARGET_RATIO = 150.0  # issue "integration at the cost of its function evaluations"
TARGET_CASE1_S = 1.0  # the full 20-orbit case1 at its own tolerances
THETA1_LIMIT_DEG = 60.0  # case1's horizon: until the reference has |θ1| over this
REF_RTOL = 1e-13  # the reference: CVODES Adams, quaternion, atol = 1e-3·rtol


def atol_for(rtol: float) -> float:
    """The absolute tolerance used with `rtol` throughout: 1e-3·rtol."""
    return rtol * 1e-3


@dataclasses.dataclass(frozen=True)
class Sweep:
    """The tolerances and fixed steps each route is run at, the cases, and the repeats."""

    quick: bool
    repeat: int
    rt_tols: list  # CVODES (quaternion and Euler; BDF at every other one in the full sweep)
    rk_tols: list  # RK4-Gill with step doubling
    rk_steps: list  # RK4-Gill fixed steps [s]
    lam_tols: list  # lambdify + DOP853
    cases: list


def sweep(quick: bool, repeat: int) -> Sweep:
    """The quick sweep (case2b only, fewer points) or the full one."""
    if quick:
        return Sweep(
            quick,
            repeat,
            rt_tols=[1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11],
            rk_tols=[1e-6, 1e-8],
            rk_steps=[2.0],
            lam_tols=[1e-6, 1e-9],
            cases=["case2b"],
        )
    return Sweep(
        quick,
        repeat,
        rt_tols=[1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12],
        rk_tols=[1e-6, 1e-8, 1e-10],
        rk_steps=[4.0, 2.0, 1.0],
        lam_tols=[1e-6, 1e-8, 1e-10, 1e-12],
        cases=["case2b", "case1"],
    )
