"""Distributions over scenario keys, and the sample of run k.

Run k's sample depends only on (seed, k): its generator is ``np.random.default_rng([seed, k])``
(NumPy's SeedSequence over the pair), and the keys are drawn in the order the study file lists
them. The results are then the same whatever the worker count or the order runs finish in.

- ``rotation``: an attitude uniform over all rotations (Haar measure, SciPy's
  ``Rotation.random``), given as the report's θ1, θ2, θ3 (Eq. 10) of that rotation; not uniform
  in the angles.
- ``isotropic = [a, b]``: a vector whose direction is uniform on the sphere and whose magnitude
  is uniform in [a, b].
- ``uniform = [a, b]``, ``normal = [mean, sd]``, ``loguniform = [a, b]``, ``choice = [...]``:
  for a number, or for each component of a list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .attitude import euler_from_dcm

__all__ = ["DISTRIBUTIONS", "Distribution", "draw", "rng_for_run"]

DISTRIBUTIONS = ("uniform", "normal", "loguniform", "choice", "rotation", "isotropic")


@dataclass(frozen=True)
class Distribution:
    """One ``[vary]`` entry: the scenario key, the distribution's name and its parameters."""

    key: str  # dotted, as --set takes it
    kind: str  # one of DISTRIBUTIONS
    args: tuple  # (a, b), (mean, sd), the choices, or ()
    size: int | None  # list length for a list key (components drawn each), None for a number

    def support(self) -> tuple[float, float] | None:
        """[low, high] of the values drawn (None: rotation, isotropic: not a bound on the key's
        components)."""
        if self.kind in ("uniform", "loguniform"):
            return float(self.args[0]), float(self.args[1])
        if self.kind == "normal":
            return (-math.inf, math.inf) if self.args[1] > 0 else (self.args[0], self.args[0])
        if self.kind == "choice":
            return float(min(self.args)), float(max(self.args))
        return None

    def draw(self, rng: np.random.Generator):
        """One value: a float, or a list of ``size`` floats."""
        if self.kind == "rotation":
            ell = Rotation.random(random_state=rng).as_matrix()
            return [float(v) for v in np.degrees(euler_from_dcm(ell))]
        if self.kind == "isotropic":
            direction = rng.standard_normal(3)
            direction /= np.linalg.norm(direction)
            magnitude = rng.uniform(*self.args)
            return [float(v) for v in magnitude * direction]
        n = 1 if self.size is None else self.size
        if self.kind == "uniform":
            values = rng.uniform(self.args[0], self.args[1], n)
        elif self.kind == "normal":
            values = rng.normal(self.args[0], self.args[1], n)
        elif self.kind == "loguniform":
            values = np.exp(rng.uniform(math.log(self.args[0]), math.log(self.args[1]), n))
        else:  # choice
            values = np.asarray(self.args, dtype=float)[rng.integers(0, len(self.args), n)]
        values = [float(v) for v in values]
        return values[0] if self.size is None else values


def rng_for_run(seed: int, k: int) -> np.random.Generator:
    """The generator of run k: depends on (seed, k) only."""
    return np.random.default_rng([int(seed), int(k)])


def draw(distributions, seed: int, k: int) -> dict:
    """Run k's sample: scenario key → value, in the order of ``distributions``."""
    rng = rng_for_run(seed, k)
    return {d.key: d.draw(rng) for d in distributions}
