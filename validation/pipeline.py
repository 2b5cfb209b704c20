"""The shipped pipeline: one scenario through ``lzeebe simulate``, its trajectory read back."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lzeebe.runtime import shadow
from lzeebe.runtime import simulate as sim
from lzeebe.runtime.outputs import read_trajectory_csv
from lzeebe.runtime.params import resolve
from lzeebe.runtime.scenario import load_scenario

from .paths import ROOT, SCENARIOS
from .report import Context, log


@dataclass
class Run:
    """One finished simulation: its scenario, summary, trajectory columns and orbit figures."""

    name: str
    scenario: dict
    summary: dict
    cols: dict  # column name → array
    period_s: float
    omega: float
    intervals: list[tuple[float, float]]
    command: str

    @property
    def t(self) -> np.ndarray:
        """Output times (s)."""
        return self.cols["t_s"]

    @property
    def orbits(self) -> np.ndarray:
        """Output times in orbits."""
        return self.t / self.period_s

    def theta(self, k: int) -> np.ndarray:
        """The attitude angle θk (rad), k = 1, 2, 3."""
        return self.cols[f"theta{k}_rad"]

    def tips(self) -> np.ndarray:
        """Every tip-deflection column side by side (m)."""
        names = [c for c in self.cols if c.startswith("tip_")]
        return np.column_stack([self.cols[c] for c in names])


def cli_simulate(path: Path, overrides: list[str]) -> str:
    """The ``lzeebe simulate`` command line that makes the same run."""
    sets = " ".join(f"--set '{o}'" if "[" in o else f"--set {o}" for o in overrides)
    return f"lzeebe simulate {path.relative_to(ROOT)} {sets}".strip()


def _simulate(sc: dict, out_dir: Path, tag: str) -> dict:
    """``simulate`` into out_dir, timed on the log; an early stop is an error."""
    w0 = time.perf_counter()
    summary = sim.simulate(sc, out_dir, quiet=True)
    log(f"  {tag}: {summary['orbits_completed']:.2f} orbits in {time.perf_counter() - w0:.1f} s")
    if not summary["finished"]:
        raise RuntimeError(f"{tag}: the run stopped early: {summary['stopped_reason']}")
    return summary


def run_case(ctx: Context, scenario_file: str, overrides: list[str], tag: str) -> Run:
    """``lzeebe simulate`` through its Python entry point, then trajectory.csv read back."""
    path = SCENARIOS / scenario_file
    sc = load_scenario(path, overrides)
    out_dir = ctx.runs / tag
    summary = _simulate(sc, out_dir, tag)
    names, data = read_trajectory_csv(out_dir / "trajectory.csv")
    res = resolve(sc)
    t_end = summary["t_end_s"]
    intervals = (
        shadow.shadow_intervals(res.geometry, 0.0, t_end)
        if sc["environment"]["shadow"] == "cylindrical"
        else []
    )
    return Run(
        tag,
        sc,
        summary,
        {n: data[:, i] for i, n in enumerate(names)},
        res.orbital_period_s,
        res.orbital_rate_rad_s,
        list(intervals),
        cli_simulate(path, overrides),
    )


def tilt_deg(run: Run) -> np.ndarray:
    """Angle between the body z axis and ±(orbit normal): arccos|c1 c2| (Eq. 10, ℓ_33)."""
    c = np.abs(np.cos(run.theta(1)) * np.cos(run.theta(2)))
    return np.degrees(np.arccos(np.clip(c, 0.0, 1.0)))


def shade(ax, run: Run) -> None:
    """Grey bands on a time-in-orbits axis where the run is in the Earth's shadow."""
    for a, b in run.intervals:
        ax.axvspan(a / run.period_s, b / run.period_s, color="0.85", lw=0, zorder=0)
