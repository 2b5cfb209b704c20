"""From states to the trajectory table: one row per output instant, in the columns of
trajectory.csv (interface.md): t, θ unwrapped, ω, q, q̇, tip deflections, in_shadow, jacobi_J.
"""

from __future__ import annotations

import numpy as np

from . import ephemeris
from .attitude import euler_from_dcm
from .integrators import Integration
from .loader import Model
from .spacecraft import Spacecraft

__all__ = ["trajectory_columns", "trajectory_table"]


def trajectory_columns(n_booms: int) -> list[str]:
    """Column names of ``trajectory.csv`` for ``n_booms`` booms (two bending coordinates each)."""
    if isinstance(n_booms, bool) or int(n_booms) != n_booms or n_booms < 0:
        raise ValueError(f"n_booms must be a non-negative integer, got {n_booms!r}")
    n = int(n_booms)
    cols = ["t_s", "theta1_rad", "theta2_rad", "theta3_rad"]
    cols += ["omega_x_rad_s", "omega_y_rad_s", "omega_z_rad_s"]
    cols += [f"q{k}" for k in range(1, 2 * n + 1)]
    cols += [f"q{k}_rate" for k in range(1, 2 * n + 1)]
    for i in range(1, n + 1):
        cols += [f"tip_v{i}_m", f"tip_w{i}_m"]
    cols += ["in_shadow", "jacobi_J"]
    return cols


def _euler_angles(model: Model, x: np.ndarray) -> np.ndarray:
    """θ1..θ3 at each row of x, unwrapped in time (from [ℓ] in the quaternion form)."""
    rows = len(x)
    if model.form == "euler":
        theta = x[:, model.layout.attitude]
    else:
        ell = np.array(model["dcm"].map(rows)(x.T)).T.reshape(rows, 3, 3).transpose(0, 2, 1)
        theta = euler_from_dcm(ell)
    return np.unwrap(theta, axis=0)


def _tip_deflections(model: Model, x: np.ndarray, pvec: np.ndarray) -> np.ndarray:
    """(rows, 2n): v1, w1, v2, w2, … from the generated ``tips``."""
    rows, n = len(x), model.n_booms
    _, defl = model["tips"].map(rows)(x.T, pvec)
    # map() lays the 2 × n blocks side by side: column r·n + i is boom i at instant r.
    return np.array(defl).reshape(2, rows, n).transpose(1, 2, 0).reshape(rows, 2 * n)


def trajectory_table(craft: Spacecraft, model: Model, run: Integration) -> np.ndarray:
    """One row per output instant, in the columns of :func:`trajectory_columns`."""
    lay = model.layout
    cols = trajectory_columns(lay.n_booms)
    rows = len(run.t)
    table = np.zeros((rows, len(cols)))
    if rows == 0:
        return table
    pvec = craft.parameter_vector(model.parameters)
    jac = np.array(model["jacobi"].map(rows)(run.x.T, run.t, pvec)).ravel()
    if craft.scenario.environment.shadow == "cylindrical":
        dark = np.asarray(ephemeris.in_shadow(craft.geometry, run.t), dtype=float)
    else:
        dark = np.zeros(rows)
    nq = lay.n_q

    def span(first: str, width: int) -> slice:
        i = cols.index(first)
        return slice(i, i + width)

    table[:, span("t_s", 1)] = run.t[:, None]
    table[:, span("theta1_rad", 3)] = _euler_angles(model, run.x)
    table[:, span("omega_x_rad_s", 3)] = run.x[:, lay.omega]
    if nq:
        table[:, span("q1", nq)] = run.x[:, lay.q]
        table[:, span("q1_rate", nq)] = run.x[:, lay.p]
        table[:, span("tip_v1_m", nq)] = _tip_deflections(model, run.x, pvec)
    table[:, cols.index("in_shadow")] = dark
    table[:, cols.index("jacobi_J")] = jac
    return table
