"""From a scenario (units in key names) to the spacecraft the generated functions take: the
orbit, the boom modes and every parameter in SI.

The parameter vector follows the manifest's order by name, so a regenerated model with another
order still receives the right numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .ephemeris import EARTH_SUN_RATE_RAD_S, SIDEREAL_YEAR_S, OrbitGeometry
from .loader import ModelError
from .modes import BoomMode, boom_mode
from .sections import Scenario

__all__ = ["SIDEREAL_YEAR_S", "Spacecraft"]


def _orbit_values(sc: Scenario) -> dict:
    """Ω, n_E and the orbit and Sun angles, in radians (Eqs. 2–12)."""
    o, rad = sc.orbit, math.radians
    return {
        "Omega": o.orbital_rate_rad_s,
        "n_E": EARTH_SUN_RATE_RAD_S if o.sun_motion else 0.0,
        "psi0": rad(o.latitude_argument_deg),
        "incl": rad(o.inclination_deg),
        "lambda_N": rad(o.node_deg),
        "alpha": rad(o.obliquity_deg),
        "lambda_E0": rad(o.sun_longitude_deg),
    }


def _environment_values(sc: Scenario) -> dict:
    """I/c and the switches ε_G, ε_A of the gravity gradient and the axial force."""
    env = sc.environment
    return {
        "I_c": env.solar_flux_W_m2 / env.speed_of_light_m_s,
        "eps_G": 1.0 if env.gravity_gradient else 0.0,
        "eps_A": 1.0 if env.axial_stiffening else 0.0,
    }


def _hub_values(sc: Scenario) -> dict:
    j = sc.hub.inertia_kg_m2
    return {"Jxxo": j.xx, "Jyyo": j.yy, "Jzzo": j.zz, "Jxyo": j.xy, "Jxzo": j.xz, "Jyzo": j.yz}


def _boom_values(i: int, bm, mode: BoomMode, damping: bool) -> dict:
    """The parameters of boom i (counted from 1): geometry, modal integrals, balloon."""
    return {
        f"beta{i}": math.radians(bm.angle_deg),
        f"gamma{i}": math.radians(bm.elevation_deg),
        f"ltip{i}": bm.root_radius_m + bm.length_m,
        f"b{i}": mode.b,
        f"J{i}": mode.J,
        f"k{i}": mode.k,
        f"G{i}": mode.G,
        f"C{i}": mode.damping(bm.damping_ratio) if damping else 0.0,
        f"phi{i}": mode.phi_tip,
        f"rb{i}": bm.balloon_radius_m,
        f"crd{i}": bm.diffuse_reflection,
    }


@dataclass(frozen=True)
class Spacecraft:
    """Everything numeric a run needs, derived once from the scenario: the orbit, the boom
    modes (equations.md §7) and the parameter values by name.

    >>> craft = lzeebe.Spacecraft.from_scenario(lzeebe.load_scenario("case1"))
    >>> round(craft.orbital_period_s, 2), round(craft.modes[0].omega_rad_s, 6)
    (5989.29, 0.023511)
    """

    scenario: Scenario
    orbit_radius_m: float
    orbital_rate_rad_s: float
    modes: tuple[BoomMode, ...]
    values: MappingProxyType  # parameter name → SI value
    geometry: OrbitGeometry

    @classmethod
    def from_scenario(cls, sc: Scenario) -> Spacecraft:
        """Modal integrals, orbit and parameter values of a scenario."""
        values = {**_orbit_values(sc), **_environment_values(sc), **_hub_values(sc)}
        modes = []
        for i, bm in enumerate(sc.booms, start=1):
            mode = boom_mode(
                bm.length_m, bm.mass_per_length_kg_m, bm.EI_N_m2, bm.tip_mass_kg, bm.root_radius_m
            )
            modes.append(mode)
            values.update(_boom_values(i, bm, mode, sc.environment.damping))
        geometry = OrbitGeometry(
            radius_m=sc.orbit.orbit_radius_m,
            rate_rad_s=values["Omega"],
            inclination_rad=values["incl"],
            node_rad=values["lambda_N"],
            latitude_argument0_rad=values["psi0"],
            sun_longitude0_rad=values["lambda_E0"],
            obliquity_rad=values["alpha"],
            sun_rate_rad_s=values["n_E"],
            earth_radius_m=sc.orbit.earth_radius_m,
        )
        return cls(
            sc,
            sc.orbit.orbit_radius_m,
            values["Omega"],
            tuple(modes),
            MappingProxyType(values),
            geometry,
        )

    @property
    def n_booms(self) -> int:
        return len(self.modes)

    @property
    def orbital_period_s(self) -> float:
        return 2 * math.pi / self.orbital_rate_rad_s

    def parameter_vector(self, names) -> np.ndarray:
        """The parameter vector in the order ``names`` (a model's ``parameters``)."""
        missing = [n for n in names if n not in self.values]
        if missing:
            raise ModelError(
                f"the generated model expects parameters this runtime does not "
                f"provide: {', '.join(missing)}; run `lzeebe derive`"
            )
        return np.array([self.values[n] for n in names], dtype=float)

    def derived_json(self) -> dict:
        """The ``derived`` object of params.json (interface.md)."""
        return {
            "orbital_rate_rad_s": self.orbital_rate_rad_s,
            "orbit_radius_m": self.orbit_radius_m,
            "orbital_period_s": self.orbital_period_s,
            "booms": [
                {
                    "beta_l": m.beta_l,
                    "omega_rad_s": m.omega_rad_s,
                    "period_s": 2 * math.pi / m.omega_rad_s,
                    "phi_tip": m.phi_tip,
                    "b": m.b,
                    "J": m.J,
                    "k": m.k,
                    "G": m.G,
                    "C": self.values[f"C{i + 1}"],
                    "tip_ratio": m.tip_ratio,
                }
                for i, m in enumerate(self.modes)
            ],
        }
