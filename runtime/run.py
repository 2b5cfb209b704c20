"""One run, in memory: Scenario → Spacecraft → SunlitSchedule → Integrator → trajectory table →
summary; and :meth:`Run.save`, which writes what a run leaves behind (interface.md)."""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import outputs, plots
from .cvodes import Cvodes
from .initial import initial_state
from .integrators import Integration, Integrator, RK4Gill
from .loader import Model, load_model
from .schedule import SunlitSchedule
from .sections import RunSection, Scenario
from .spacecraft import Spacecraft
from .summary import run_summary
from .trajectory import trajectory_columns, trajectory_table

__all__ = ["OutputError", "Run", "integrator_for", "simulate"]


class OutputError(Exception):
    """An output folder that cannot be created or written; the message names it."""


def integrator_for(run: RunSection, quiet: bool = False) -> Integrator:
    """The integrator a scenario's [run] section asks for."""
    if run.integrator == "rk4-gill":
        return RK4Gill(rtol=run.rtol, atol=run.atol, step_s=run.rk4_step_s)
    return Cvodes(rtol=run.rtol, atol=run.atol, method=run.cvodes_method, quiet=quiet)


def writable_folder(out: Path) -> Path:
    """Create ``out`` if needed and check that files can be written there; OutputError if not."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".lzeebe-write-test.{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise OutputError(f"output folder {out}: cannot be written ({reason})") from None
    return out


@dataclass(frozen=True, eq=False)
class Run:
    """A finished (or stopped) run held in memory.

    ``table``: a pandas DataFrame with exactly the trajectory.csv columns; ``summary``: the
    summary.json dict; ``params``: the params.json dict (the scenario as resolved, plus
    ``derived``). ``integration`` holds the raw states, ``spacecraft`` and ``schedule`` the
    stages that made them.

    >>> run = lzeebe.simulate(lzeebe.load_scenario("case2b", ["run.orbits=1"]))
    >>> run.summary["finished"], list(run.table.columns[:4])
    (True, ['t_s', 'theta1_rad', 'theta2_rad', 'theta3_rad'])
    >>> run.save("runs/case2b")            # trajectory.csv, params.json, summary.json, plots
    PosixPath('runs/case2b')
    """

    scenario: Scenario
    spacecraft: Spacecraft
    schedule: SunlitSchedule
    model: Model
    integration: Integration
    array: np.ndarray  # the table as a float array, columns as trajectory_columns(n_booms)
    summary: dict
    params: dict

    @property
    def columns(self) -> list[str]:
        return trajectory_columns(self.model.n_booms)

    @property
    def table(self):
        """The trajectory as a pandas DataFrame (trajectory.csv's columns)."""
        import pandas as pd

        return pd.DataFrame(self.array, columns=self.columns)

    @property
    def finished(self) -> bool:
        return bool(self.summary["finished"])

    def save(self, out, *, compute_wall_s: float | None = None) -> Path:
        """Write trajectory.csv, params.json, summary.json and the plots into ``out``
        (created if needed); returns the folder. Every file is written atomically.
        summary.json gains ``csv_wall_s``, ``plot_wall_s`` and a ``total_wall_s`` that includes
        them (and ``run.summary`` with it)."""
        out = writable_folder(out)
        w0 = time.perf_counter()
        outputs.atomic_write_json(out / "params.json", self.params)
        outputs.write_trajectory_csv(out / "trajectory.csv", self.columns, self.array)
        csv_wall = time.perf_counter() - w0
        w0 = time.perf_counter()
        t_last = self.integration.t[-1] if len(self.integration.t) else None
        shown = [(a, b) for a, b in self.schedule.intervals if t_last is not None and a <= t_last]
        plots.plot_run(
            out,
            self.scenario.name,
            self.columns,
            self.array,
            self.spacecraft.orbital_period_s,
            shown,
        )
        plot_wall = time.perf_counter() - w0
        base = self.summary["compute_wall_s"] if compute_wall_s is None else compute_wall_s
        walls = {
            "csv_wall_s": csv_wall,
            "plot_wall_s": plot_wall,
            "total_wall_s": base + csv_wall + plot_wall,
        }
        self.summary.update(walls)
        outputs.atomic_write_json(out / "summary.json", self.summary)
        return out


def _progress_bar(sc: Scenario, craft: Spacecraft, t_end: float):
    """A tqdm bar in orbits on stderr (only on a terminal), and its update function."""
    if not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm

    bar = tqdm(
        total=round(t_end / craft.orbital_period_s, 2),
        unit="orbit",
        file=sys.stderr,
        desc=sc.name,
        bar_format="{l_bar}{bar}| {n:.2f}/{total} orbits",
    )

    def update(t):
        bar.n = round(t / craft.orbital_period_s, 2)
        bar.refresh()

    return bar, update


def simulate(
    scenario: Scenario,
    *,
    out=None,
    progress: bool = False,
    integrator: Integrator | None = None,
    quiet: bool = True,
) -> Run:
    """Integrate a scenario in memory and return the :class:`Run`.

    scenario: from :func:`lzeebe.load_scenario`.
    out: if given, a folder to write the run into (as :meth:`Run.save`); it is checked before
        the integration starts, and an OutputError names it if it cannot be written.
    progress: show a progress bar in orbits on stderr (on a terminal).
    integrator: an :class:`lzeebe.Cvodes` or :class:`lzeebe.RK4Gill` to use instead of the one
        the scenario's [run] section names.
    quiet: silence CVODES's own warnings (on by default; the CLI turns it off without --quiet).

    The run stops early, keeping every instant reached, on Ctrl-C, an integrator failure or the
    Euler form nearing θ1 = ±90°: ``run.summary["finished"]`` is then False and
    ``run.summary["stopped_reason"]`` says why.

    >>> sc = lzeebe.load_scenario("case2b", ["run.orbits=1"])
    >>> run = lzeebe.simulate(sc)
    >>> round(float(run.table["theta2_rad"].abs().max()), 3)        # rad: θ2 about ±5°
    0.087
    """
    t_start = time.perf_counter()
    if out is not None:
        out = writable_folder(out)
    craft = Spacecraft.from_scenario(scenario)
    n = scenario.n_booms
    model = load_model(n, scenario.run.attitude)
    euler = model if model.form == "euler" else load_model(n, "euler", keys=["dcm", "jac_f_x"])
    x0 = initial_state(craft, model, euler)
    schedule = SunlitSchedule.for_spacecraft(craft)
    integ = integrator if integrator is not None else integrator_for(scenario.run, quiet)
    pvec = craft.parameter_vector(model.parameters)
    params = {**scenario.to_dict(), "derived": craft.derived_json()}
    if out is not None:  # there from the start: a run killed mid-way still says what it was
        outputs.atomic_write_json(out / "params.json", params)
    bar, update = _progress_bar(scenario, craft, schedule.t_end_s) if progress else (None, None)
    try:
        result = integ.integrate(model, pvec, x0, schedule, update)
    finally:
        if bar is not None:
            bar.close()
    array = trajectory_table(craft, model, result)
    summary = run_summary(craft, model, schedule, result, array, integ.name)
    summary["compute_wall_s"] = summary["total_wall_s"] = time.perf_counter() - t_start
    run = Run(scenario, craft, schedule, model, result, array, summary, params)
    if out is not None:
        run.save(out)
    return run
