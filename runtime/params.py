"""From a resolved scenario (units in key names) to the SI numbers the generated functions take.

The parameter vector follows the manifest's order by name, so a regenerated model with another
order still receives the right numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model import ModelError
from .modes import BoomMode, boom_mode
from .scenario import orbit_radius_m, orbital_rate_rad_s
from .shadow import OrbitGeometry

SIDEREAL_YEAR_S = 365.256363 * 86400.0


@dataclass
class Resolved:
    """Everything numeric a run needs, derived once from the scenario."""

    scenario: dict
    orbit_radius_m: float
    orbital_rate_rad_s: float
    modes: list[BoomMode]
    values: dict  # parameter name → SI value
    geometry: OrbitGeometry

    @property
    def orbital_period_s(self) -> float:
        return 2 * math.pi / self.orbital_rate_rad_s

    def vector(self, names: list[str]) -> np.ndarray:
        """The parameter vector in the order ``names`` (from the manifest)."""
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


def resolve(scenario: dict) -> Resolved:
    """Modal integrals, orbit and parameter values of a resolved scenario."""
    orbit, env, hub = scenario["orbit"], scenario["environment"], scenario["hub"]["inertia_kg_m2"]
    radius = orbit_radius_m(scenario)
    rate = orbital_rate_rad_s(scenario)
    rad = math.radians
    sun_rate = 2 * math.pi / SIDEREAL_YEAR_S if orbit["sun_motion"] else 0.0
    values = {
        "Omega": rate,
        "n_E": sun_rate,
        "psi0": rad(orbit["latitude_argument_deg"]),
        "incl": rad(orbit["inclination_deg"]),
        "lambda_N": rad(orbit["node_deg"]),
        "alpha": rad(orbit["obliquity_deg"]),
        "lambda_E0": rad(orbit["sun_longitude_deg"]),
        "I_c": env["solar_flux_W_m2"] / env["speed_of_light_m_s"],
        "eps_G": 1.0 if env["gravity_gradient"] else 0.0,
        "eps_A": 1.0 if env["axial_stiffening"] else 0.0,
        "Jxxo": hub["xx"],
        "Jyyo": hub["yy"],
        "Jzzo": hub["zz"],
        "Jxyo": hub["xy"],
        "Jxzo": hub["xz"],
        "Jyzo": hub["yz"],
    }
    modes = []
    for i, bm in enumerate(scenario["booms"], start=1):
        mode = boom_mode(
            bm["length_m"],
            bm["mass_per_length_kg_m"],
            bm["EI_N_m2"],
            bm["tip_mass_kg"],
            bm["root_radius_m"],
        )
        modes.append(mode)
        values.update(
            {
                f"beta{i}": rad(bm["angle_deg"]),
                f"ltip{i}": bm["root_radius_m"] + bm["length_m"],
                f"b{i}": mode.b,
                f"J{i}": mode.J,
                f"k{i}": mode.k,
                f"G{i}": mode.G,
                f"C{i}": mode.damping(bm["damping_ratio"]) if env["damping"] else 0.0,
                f"phi{i}": mode.phi_tip,
                f"rb{i}": bm["balloon_radius_m"],
                f"crd{i}": bm["diffuse_reflection"],
            }
        )
    geometry = OrbitGeometry(
        radius_m=radius,
        rate_rad_s=rate,
        inclination_rad=values["incl"],
        node_rad=values["lambda_N"],
        latitude_argument0_rad=values["psi0"],
        sun_longitude0_rad=values["lambda_E0"],
        obliquity_rad=values["alpha"],
        sun_rate_rad_s=sun_rate,
        earth_radius_m=orbit["earth_radius_m"],
    )
    return Resolved(scenario, radius, rate, modes, values, geometry)


def quaternion_from_dcm(ell: np.ndarray) -> np.ndarray:
    """(e0, e1, e2, e3) with [ℓ] = (e0² − ē·ē)1 + 2ēēᵀ − 2e0[ẽ] (Shepperd's method, e0 ≥ 0)."""
    c = np.asarray(ell, dtype=float)
    tr = np.trace(c)
    cands = [1 + tr, 1 + 2 * c[0, 0] - tr, 1 + 2 * c[1, 1] - tr, 1 + 2 * c[2, 2] - tr]
    k = int(np.argmax(cands))
    s = 2 * math.sqrt(cands[k])  # = 4 |e_k|
    a, b, d = c[1, 2] - c[2, 1], c[2, 0] - c[0, 2], c[0, 1] - c[1, 0]  # 4 e0 (e1, e2, e3)
    if k == 0:
        e = [s / 4, a / s, b / s, d / s]
    elif k == 1:
        e = [a / s, s / 4, (c[0, 1] + c[1, 0]) / s, (c[0, 2] + c[2, 0]) / s]
    elif k == 2:
        e = [b / s, (c[0, 1] + c[1, 0]) / s, s / 4, (c[1, 2] + c[2, 1]) / s]
    else:
        e = [d / s, (c[0, 2] + c[2, 0]) / s, (c[1, 2] + c[2, 1]) / s, s / 4]
    e = np.array(e)
    return e if e[0] >= 0 else -e


def euler_from_dcm(ell: np.ndarray) -> np.ndarray:
    """(θ1, θ2, θ3) of Eq. (10): ℓ32 = s1, (ℓ31, ℓ33) = c1(s2, c2), (ℓ12, ℓ22) = c1(s3, c3)."""
    ell = np.asarray(ell)
    th1 = np.arcsin(np.clip(ell[..., 2, 1], -1.0, 1.0))
    th2 = np.arctan2(ell[..., 2, 0], ell[..., 2, 2])
    th3 = np.arctan2(ell[..., 0, 1], ell[..., 1, 1])
    return np.stack([th1, th2, th3], axis=-1)
