"""One comparison case: scenario, horizon, schedule (segments, output grid), initial states; and
the generated models every case runs on."""

from __future__ import annotations

import dataclasses

import numpy as np

import lzeebe


def load_models():
    """The generated 3-boom quaternion and Euler models. If ``load_model`` refuses them as stale
    (derivation/ edited since generated/ was made), say so and time generated/ as it is:
    ``staleness_check=False`` still checks the boom count, the CasADi version and every file
    hash, and the ẋ agreement check shows whether its equations are those derived now."""
    try:
        return lzeebe.load_model(3, "quaternion"), lzeebe.load_model(3, "euler")
    except lzeebe.ModelError as exc:
        print(f"note: load_model refused generated/ ({exc})\n  → timing generated/ as it is.")
    return (
        lzeebe.load_model(3, "quaternion", staleness_check=False),
        lzeebe.load_model(3, "euler", staleness_check=False),
    )


@dataclasses.dataclass
class Case:
    """A scenario set up once, so that every route integrates the same problem."""

    name: str
    scenario: lzeebe.Scenario
    craft: lzeebe.Spacecraft
    schedule: lzeebe.SunlitSchedule  # shadow intervals, ν(t), output instants, segment ends
    x0: dict  # form → initial state

    @property
    def t_end(self) -> float:
        return self.schedule.t_end_s

    @property
    def t_out(self) -> np.ndarray:
        return self.schedule.t_out

    @property
    def bounds(self) -> tuple:
        """Integration boundaries: 0, the shadow switches, the chunk ends, t_end."""
        return self.schedule.bounds

    @property
    def n_segments(self) -> int:
        """The number of integration segments."""
        return len(self.bounds) - 1

    @property
    def period(self) -> float:
        return self.craft.orbital_period_s

    def parameters(self, model) -> np.ndarray:
        """The parameter vector in `model`'s order."""
        return self.craft.parameter_vector(model.parameters)


def make_case(name: str, quat, euler, t_end: float | None = None) -> Case:
    """The shipped scenario `name` over t_end (default: the scenario's own duration)."""
    sc = lzeebe.load_scenario(name)
    craft = lzeebe.Spacecraft.from_scenario(sc)
    schedule = lzeebe.SunlitSchedule.for_spacecraft(craft, t_end_s=t_end)
    x0 = {m.form: lzeebe.initial_state(craft, m, euler) for m in (quat, euler)}
    return Case(name, sc, craft, schedule, x0)
