"""summary.json: how a run ended and what it cost, from the trajectory table (interface.md)."""

from __future__ import annotations

import numpy as np

from .integrators import Integration
from .loader import Model
from .schedule import SunlitSchedule
from .spacecraft import Spacecraft
from .trajectory import trajectory_columns

__all__ = ["run_summary"]


def _relative_drift(h: np.ndarray) -> float:
    """max |h − h0| / |h0| of the Jacobi integral (0 for an empty run)."""
    if not len(h):
        return 0.0
    return float(np.max(np.abs(h - h[0])) / max(abs(h[0]), np.finfo(float).tiny))


def run_summary(
    craft: Spacecraft,
    model: Model,
    schedule: SunlitSchedule,
    run: Integration,
    table: np.ndarray,
    integrator_name: str,
) -> dict:
    """The summary of a run, without the wall times of writing it (added by Run.save)."""
    cols = trajectory_columns(model.n_booms)
    n = model.n_booms
    first_tip = cols.index("tip_v1_m") if n else 0
    tips = table[:, first_tip : first_tip + 2 * n]
    t_last = float(run.t[-1]) if len(run.t) else 0.0
    summary = {
        "finished": run.finished,
        "stopped_reason": run.stopped_reason,
        "t_end_s": t_last,
        "t_requested_s": schedule.t_end_s,
        "orbits_completed": t_last / craft.orbital_period_s,
        "integration_wall_s": run.wall_s,
        "steps": run.steps,
        "rhs_evaluations": run.rhs_evaluations,
        "max_tip_deflection_m": float(np.max(np.abs(tips))) if tips.size else 0.0,
        "shadow_entries": schedule.shadow_entries(t_last),
        "final_theta_rad": table[-1, 1:4].tolist() if len(table) else [],
        "integrator": integrator_name,
        "attitude": model.form,
        "backend": model.backend,
        "jacobi_relative_drift": _relative_drift(table[:, cols.index("jacobi_J")]),
    }
    if model.form == "quaternion" and len(run.x):
        norms = np.linalg.norm(run.x[:, model.layout.attitude], axis=1)
        summary["quaternion_norm_drift"] = float(np.max(np.abs(norms - 1.0)))
    return summary
