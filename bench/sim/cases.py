"""One comparison case: scenario, horizon, integration segments, output grid, initial states."""

from __future__ import annotations

import dataclasses

import numpy as np

from . import lzeebe_api as lz


@dataclasses.dataclass
class Case:
    """A scenario set up once, so that every route integrates the same problem."""

    name: str
    res: lz.Resolved
    t_end: float
    t_out: np.ndarray
    bounds: list  # integration boundaries: the shadow switches and chunk ends
    intervals: list  # shadow intervals
    x0: dict  # form → initial state

    @property
    def n_segments(self) -> int:
        """The number of integration segments."""
        return len(self.bounds) - 1


def make_case(name: str, quat, euler, t_end: float | None = None) -> Case:
    """scenarios/<name>.toml over t_end (default: the scenario's own duration)."""
    sc = lz.load_scenario(lz.SCENARIOS / f"{name}.toml", [])
    res = lz.resolve(sc)
    t_end = lz.run_duration_s(res) if t_end is None else t_end
    t_out = lz.output_times(t_end, sc["run"]["output_step_s"])
    bounds, intervals = lz.segments(res, t_end)
    x0 = {m.form: lz.initial_state(res, m, euler) for m in (quat, euler)}
    return Case(name, res, t_end, t_out, bounds, intervals, x0)


def with_run(res: lz.Resolved, **run) -> lz.Resolved:
    """`res` with some [run] settings replaced (rtol, atol, cvodes_method, rk4_step_s, ...)."""
    sc = dict(res.scenario)
    sc["run"] = {**sc["run"], **run}
    return dataclasses.replace(res, scenario=sc)
