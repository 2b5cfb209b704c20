"""When the radiation force acts: the shadow intervals, the sunlit fraction ν(t), the output
instants and the ends of the integration segments.

Shadow depends on time alone (Eq. 78), so the switching instants are found before integrating
(runtime/ephemeris.py) and the integration is split there: no step straddles the switch of the
radiation force. Intervals are half-open, [enter, exit): a step that starts at a switch sees the
state after it.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from . import ephemeris
from .spacecraft import Spacecraft

__all__ = ["CHUNK_ORBITS", "Segment", "SunlitSchedule", "output_times"]

CHUNK_ORBITS = 1.0  # longest segment handed to an integrator in one call (Ctrl-C between calls)
_OUTPUT_ATOL_S = 1e-9  # a segment end this close to an output instant is that instant


def output_times(t_end: float, step: float) -> np.ndarray:
    """0, step, 2·step, … up to t_end, and t_end itself."""
    n = int(math.floor(t_end / step + 1e-9))
    t = np.arange(n + 1) * step
    if t_end - t[-1] > 1e-9 * max(1.0, t_end):
        t = np.append(t, t_end)
    return t


@dataclass(frozen=True, eq=False)
class Segment:
    """One stretch [ta, tb] with a constant ν; ``grid`` are the instants to report in (ta, tb]
    (the output instants inside, and tb), ``is_output`` which of them are output instants."""

    ta: float
    tb: float
    nu: float
    grid: np.ndarray
    is_output: np.ndarray  # bool, same length as grid


@dataclass(frozen=True, eq=False)
class SunlitSchedule:
    """The shadow intervals (not clipped at t_end), ν(t), output instants and segment ends.

    >>> craft = lzeebe.Spacecraft.from_scenario(lzeebe.load_scenario("case1"))
    >>> sched = lzeebe.SunlitSchedule.for_spacecraft(craft)
    >>> sched.nu(0.0), len(sched.intervals), bool(sched.t_out[-1] == sched.t_end_s)
    (0.0, 22, True)
    """

    t_end_s: float
    t_out: np.ndarray  # output instants, 0 … t_end
    intervals: tuple[tuple[float, float], ...]  # (t_enter, t_exit), sorted, disjoint
    radiation: bool  # False: ν = 0 throughout
    bounds: tuple[float, ...]  # segment ends: 0, the switches, every CHUNK_ORBITS, t_end

    @classmethod
    def for_spacecraft(
        cls, craft: Spacecraft, t_end_s: float | None = None, output_step_s: float | None = None
    ) -> SunlitSchedule:
        """The schedule of a run of ``craft``'s scenario (its duration and output step unless
        given)."""
        sc = craft.scenario
        t_end = sc.duration_s if t_end_s is None else float(t_end_s)
        step = sc.run.output_step_s if output_step_s is None else float(output_step_s)
        if sc.environment.shadow == "cylindrical":
            # Found past t_end, so that a run ending in shadow does not see a clipped "exit".
            horizon = t_end + craft.orbital_period_s
            intervals = ephemeris.shadow_intervals(craft.geometry, 0.0, horizon)
        else:
            intervals = []
        switches = [t for iv in intervals for t in iv if 0.0 < t < t_end]
        chunk = CHUNK_ORBITS * craft.orbital_period_s
        bounds = sorted({0.0, t_end, *switches, *np.arange(chunk, t_end, chunk)})
        return cls(
            t_end,
            output_times(t_end, step),
            tuple(intervals),
            bool(sc.environment.radiation),
            tuple(float(b) for b in bounds),
        )

    @property
    def switches(self) -> list[float]:
        """Shadow entries and exits strictly inside (0, t_end)."""
        return [t for iv in self.intervals for t in iv if 0.0 < t < self.t_end_s]

    def in_shadow(self, t) -> np.ndarray | bool:
        """True inside a shadow interval [enter, exit); bool or bool array."""
        t = np.asarray(t, dtype=float)
        if not self.intervals:
            out = np.zeros(t.shape, dtype=bool)
        else:
            enter = np.array([a for a, _ in self.intervals])
            leave = np.array([b for _, b in self.intervals])
            k = np.searchsorted(enter, t, side="right") - 1
            out = (k >= 0) & (t < leave[np.maximum(k, 0)])
        return bool(out) if out.ndim == 0 else out

    def nu(self, t) -> float | np.ndarray:
        """The sunlit fraction ν(t) multiplying the radiation force: 0 in shadow or with the
        radiation off, else 1."""
        if not self.radiation:
            return 0.0 if np.ndim(t) == 0 else np.zeros(np.shape(t))
        lit = 1.0 - np.asarray(self.in_shadow(t), dtype=float)
        return float(lit) if lit.ndim == 0 else lit

    def segments(self) -> Iterator[Segment]:
        """The segments in order, each with its output instants (found by bisection, so the work
        per segment does not grow with the run's length)."""
        t_out = self.t_out
        claimed = 0  # the last output instant reported (t_out[0] = 0 is the initial state)
        for ta, tb in zip(self.bounds[:-1], self.bounds[1:], strict=True):
            # not ``claimed`` again: an end just before an output instant stood for it
            lo = max(int(np.searchsorted(t_out, ta, side="right")), claimed + 1)
            hi = int(np.searchsorted(t_out, tb, side="left"))
            inner = t_out[lo:hi]
            near = [
                j
                for j in (hi - 1, hi)
                if lo <= j < len(t_out) and abs(t_out[j] - tb) <= _OUTPUT_ATOL_S
            ]
            end_is_output = bool(near)
            if near:
                claimed = near[-1]
            if hi > lo and abs(inner[-1] - tb) <= _OUTPUT_ATOL_S:
                inner = inner[:-1]  # tb itself stands for that instant
            grid = np.append(inner, tb)
            is_output = np.ones(grid.size, dtype=bool)
            is_output[-1] = end_is_output
            yield Segment(ta, tb, self.nu(0.5 * (ta + tb)), grid, is_output)

    def shadow_entries(self, t_last: float) -> int:
        """Shadow entries in (0, t_last]."""
        return sum(1 for a, _ in self.intervals if 0.0 < a <= t_last)
