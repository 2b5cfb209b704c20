"""The scenario as typed, frozen data: one dataclass per section of the TOML file.

:func:`lzeebe.load_scenario` validates the file (runtime/scenario.py) and returns a
:class:`Scenario`. The field names are the file's keys, with their units; of each pair of
alternatives (``altitude_m`` | ``radius_m``, ``orbits`` | ``duration_s``, ``q`` |
``tip_deflection_m``) the one not given is ``None``. :meth:`Scenario.to_dict` gives back the
resolved file as a plain dict (what params.json holds), in the file's key order.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from .kepler import J2_EGM96

__all__ = [
    "BoomSection",
    "EnvironmentSection",
    "HubInertia",
    "HubSection",
    "InitialSection",
    "OrbitSection",
    "RunSection",
    "Scenario",
]


def _from_dict(cls, data: dict):
    """An instance of the dataclass ``cls`` from a resolved section; lists become tuples."""
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name not in data:
            kwargs[f.name] = None
            continue
        v = data[f.name]
        sub = _SUBSECTIONS.get((cls.__name__, f.name))
        if sub is not None:
            v = tuple(_from_dict(sub, b) for b in v) if isinstance(v, list) else _from_dict(sub, v)
        elif isinstance(v, list):
            v = tuple(v)
        kwargs[f.name] = v
    return cls(**kwargs)


def _to_dict(obj) -> dict:
    """The resolved-file dict of a section: None (an alternative not given) is left out."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if v is None:
            continue
        if dataclasses.is_dataclass(v):
            v = _to_dict(v)
        elif isinstance(v, tuple):
            v = [_to_dict(b) if dataclasses.is_dataclass(b) else b for b in v]
        out[f.name] = v
    return out


@dataclass(frozen=True)
class OrbitSection:
    """[orbit]: the orbit and the Sun's place (angles in degrees as in the file). The report's
    orbit is circular in a fixed plane; ``eccentricity`` > 0 makes it an ellipse (the size keys
    then give its semi-major axis) and ``nodal_precession`` turns its node at the J2 rate."""

    altitude_m: float | None
    radius_m: float | None
    inclination_deg: float
    node_deg: float
    latitude_argument_deg: float
    sun_longitude_deg: float
    obliquity_deg: float
    sun_motion: bool
    mu_m3_s2: float
    earth_radius_m: float
    eccentricity: float = 0.0
    perigee_argument_deg: float = 0.0
    nodal_precession: bool = False
    J2: float = J2_EGM96

    @property
    def orbit_radius_m(self) -> float:
        """R_c: radius_m if given, else earth_radius_m + altitude_m (the semi-major axis a of
        an eccentric orbit)."""
        if self.radius_m is not None:
            return float(self.radius_m)
        return self.earth_radius_m + self.altitude_m

    @property
    def perigee_radius_m(self) -> float:
        """a(1 − e)."""
        return self.orbit_radius_m * (1.0 - self.eccentricity)

    @property
    def orbital_rate_rad_s(self) -> float:
        """Ω = sqrt(μ / R_c³) of the circular orbit (the mean motion n = sqrt(μ/a³))."""
        return math.sqrt(self.mu_m3_s2 / self.orbit_radius_m**3)

    @property
    def general(self) -> bool:
        """Not the report's circle in a fixed plane: an eccentric or precessing orbit."""
        return self.eccentricity > 0.0 or bool(self.nodal_precession)

    @property
    def period_s(self) -> float:
        return 2 * math.pi / self.orbital_rate_rad_s


@dataclass(frozen=True)
class HubInertia:
    """J_xxo … J_yzo of the hub about C (kg·m²); products are ∫xy dm etc."""

    xx: float
    yy: float
    zz: float
    xy: float
    xz: float
    yz: float


@dataclass(frozen=True)
class HubSection:
    """[hub]."""

    inertia_kg_m2: HubInertia
    mass_kg: float | None  # needed with model.free_hub (the report's model has no hub mass)


@dataclass(frozen=True)
class BoomSection:
    """One [[booms]] table."""

    angle_deg: float
    elevation_deg: float
    length_m: float
    root_radius_m: float
    mass_per_length_kg_m: float
    EI_N_m2: float
    tip_mass_kg: float
    balloon_radius_m: float
    specular_reflection: float
    diffuse_reflection: float
    damping_ratio: float


@dataclass(frozen=True)
class EnvironmentSection:
    """[environment]: which effects act, and the constants of radiation."""

    solar_flux_W_m2: float
    speed_of_light_m_s: float
    radiation: bool
    shadow: str  # "cylindrical" (the report's), "none" or "conical" (umbra and penumbra)
    gravity_gradient: bool
    axial_stiffening: bool
    damping: bool


@dataclass(frozen=True)
class InitialSection:
    """[initial]: the attitude, rates and deflections at t = 0."""

    frame: str  # "orbital" or "inertial"
    theta_deg: tuple[float, float, float]
    theta_rate_deg_s: tuple[float, float, float]
    omega_deg_s: tuple[float, float, float]  # frame = "inertial": ω relative to inertial space
    q: tuple[float, ...] | None
    tip_deflection_m: tuple[float, ...] | None
    q_rate: tuple[float, ...]


@dataclass(frozen=True)
class RunSection:
    """[run]: duration, output step and the integrator's settings."""

    orbits: float | None
    duration_s: float | None
    output_step_s: float
    rtol: float
    atol: float
    attitude: str  # "quaternion" or "euler"
    integrator: str  # "auto", "cvodes", "dop853" or "rk4-gill"
    max_step_s: float
    rk4_step_s: float
    cvodes_method: str  # "adams" or "bdf"


@dataclass(frozen=True)
class ModelSection:
    """[model]: what the generated model keeps of the booms."""

    modes_per_boom: int  # bending modes per boom and direction (the report: 1)
    free_hub: bool  # the hub moves relative to the mass centre (the report: False)


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: every default filled in, SI or unit-named values as in the file.

    >>> sc = lzeebe.load_scenario("case2b")
    >>> sc.name, sc.n_booms, sc.run.rtol, sc.booms[0].EI_N_m2
    ('case2b', 3, 1e-09, 5.0)
    >>> sc.to_dict()["run"]["rtol"]
    1e-09
    """

    name: str
    orbit: OrbitSection
    hub: HubSection
    booms: tuple[BoomSection, ...]
    environment: EnvironmentSection
    initial: InitialSection
    run: RunSection
    model: ModelSection

    @classmethod
    def from_dict(cls, resolved: dict) -> Scenario:
        """From the dict the validator returns (runtime/scenario.py); not a validation."""
        return _from_dict(cls, resolved)

    def to_dict(self) -> dict:
        """The resolved scenario as plain data, in the file's key order (params.json)."""
        return _to_dict(self)

    @property
    def n_booms(self) -> int:
        return len(self.booms)

    @property
    def modes_per_boom(self) -> int:
        return int(self.model.modes_per_boom)

    @property
    def orbit_model(self) -> str:
        """The orbit of the generated model a run needs: "circular" (the report's, generated/
        boomsN) or "eccentric" (orbit.eccentricity > 0 or orbit.nodal_precession; generated/
        boomsNe)."""
        return "eccentric" if self.orbit.general else "circular"

    @property
    def model_options(self) -> dict:
        """The generated model this scenario needs, as ``load_model``'s keywords beyond the
        boom count: ``modes``, ``orbit`` (:attr:`orbit_model`) and ``free_hub``."""
        return {
            "modes": self.modes_per_boom,
            "orbit": self.orbit_model,
            "free_hub": bool(self.model.free_hub),
        }

    @property
    def duration_s(self) -> float:
        """The run's length: duration_s, or orbits × the orbital period."""
        if self.run.duration_s is not None:
            return float(self.run.duration_s)
        return self.run.orbits * self.orbit.period_s


_SUBSECTIONS = {
    ("Scenario", "orbit"): OrbitSection,
    ("Scenario", "hub"): HubSection,
    ("Scenario", "booms"): BoomSection,
    ("Scenario", "environment"): EnvironmentSection,
    ("Scenario", "initial"): InitialSection,
    ("Scenario", "run"): RunSection,
    ("Scenario", "model"): ModelSection,
    ("HubSection", "inertia_kg_m2"): HubInertia,
}
