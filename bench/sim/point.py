"""The record of one timed run of one route at one tolerance."""

from __future__ import annotations

import dataclasses
import math

import numpy as np


@dataclasses.dataclass
class Point:
    """Timing and counts of a run; errors are filled in once the reference is known."""

    route: str
    tol: str
    wall: float  # median wall time [s]
    runs: int
    steps: int
    nfev: int
    x: np.ndarray  # states at the output instants, in the route's form
    form: str
    finished: bool = True
    err: dict = dataclasses.field(default_factory=dict)  # group → error
    t_worst: float = math.nan  # output instant of the largest error [orbits]

    @property
    def err_max(self) -> float:
        """The largest error over the groups (inf before the errors are known)."""
        return max(self.err.values()) if self.err else math.inf
