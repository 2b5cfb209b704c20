"""The lambdified ẋ against the generated Euler f at a generic state, and one evaluation's cost."""

from __future__ import annotations

import numpy as np
from _common import per_call_s

T_PROBE = 1234.5  # [s]
NU_PROBE = 1.0  # in sunlight


def generic_euler_state() -> np.ndarray:
    """A state of the 3-boom Euler form with every block nonzero."""
    return np.concatenate(
        [1e-3 * np.arange(1, 7), [1e-4, -2e-4, 1.2e-3], 1e-2 * np.arange(1, 7), [0.1, -0.2, 0.3]]
    )


def rhs_agreement(lam_rhs, euler, pvec, xs) -> float:
    """max |ẋ_lambdify − f_generated| / max |f_generated| at xs."""
    f_gen = np.array(euler["f"](xs, T_PROBE, pvec, NU_PROBE)).ravel()
    return np.max(np.abs(lam_rhs(T_PROBE, xs, pvec, NU_PROBE) - f_gen)) / np.max(np.abs(f_gen))


def check_rhs(lam_rhs, euler, case) -> None:
    """Print the agreement (generated/ may be stale) and the µs of one ẋ evaluation each way."""
    pvec = case.parameters(euler)
    xs = generic_euler_state()
    diff = rhs_agreement(lam_rhs, euler, pvec, xs)
    print(f"agreement of the lambdified ẋ with generated euler f at a generic state: {diff:.1e}")
    for fn, label in (
        (lambda: lam_rhs(T_PROBE, xs, pvec, NU_PROBE), "lambdify + numpy solve"),
        (
            lambda: np.array(euler["f"](xs, T_PROBE, pvec, NU_PROBE)).ravel(),
            "generated f called from Python (as RK4-Gill does)",
        ),
    ):
        print(f"  one ẋ evaluation, {label}: {per_call_s(fn) * 1e6:.1f} µs")
