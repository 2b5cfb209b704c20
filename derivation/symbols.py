"""The model description the derivation takes, and the symbols it derives with.

A :class:`ModelDescription` fixes only what changes the *structure* of the equations: the boom
count, the modes per boom, and which effects are derived into them. Every physical constant
(hub inertia, boom azimuths β_i and elevations γ_i, modal integrals b_i, J_i, k_i, G_i, C_i,
φ_i(ℓ_i), balloon radii and coefficients, Ω, I/c, the orbit and Sun angles) stays a symbol, so
one derivation serves every spacecraft with that boom count, planar or not. The four-boom
designs (the report's tetrahedron, or four booms in the plane) are ``ModelDescription(n_booms=4)``.

State order (Eq. 58), stated here once and used everywhere::

    x = (p_1..p_2n, ω_x, ω_y, ω_z, q_1..q_2n, attitude)        # EOM: [A] ẋ = {X}

with ``attitude = θ1, θ2, θ3`` (Euler form, the report's) or ``e0, e1, e2, e3`` (a unit
quaternion of the body relative to the orbital axes abc). Boom i carries q_{2i−1} = v_i (along
n_i, horizontal and normal to the boom) and q_{2i} = w_i (along e_i × n_i: out of the spacecraft
plane for a boom in it); p_k = q̇_k.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import sympy as sp

ATTITUDE_FORMS = ("euler", "quaternion")


@dataclass(frozen=True)
class ModelDescription:
    """What the derivation is asked to derive.

    n_booms: number of booms (the report: 3); each one's direction (β_i, γ_i) is a parameter.
    modes_per_boom: bending modes per boom and direction (the report: 1; only 1 is derived).
    gravity_gradient, radiation, damping, axial_stiffening: effects derived into the equations.
    """

    n_booms: int = 3
    modes_per_boom: int = 1
    gravity_gradient: bool = True
    radiation: bool = True
    damping: bool = True
    axial_stiffening: bool = True

    def __post_init__(self):
        problems = []
        if not isinstance(self.n_booms, int) or self.n_booms < 1:
            problems.append(f"n_booms = {self.n_booms!r}: expected a whole number ≥ 1")
        if self.modes_per_boom != 1:
            problems.append(
                f"modes_per_boom = {self.modes_per_boom!r}: only the report's single mode per "
                "boom is derived; use modes_per_boom = 1"
            )
        if problems:
            raise ValueError("model description: " + "; ".join(problems))

    @property
    def name(self) -> str:
        """Folder name under generated/: ``booms3`` and so on."""
        return f"booms{self.n_booms}"

    @property
    def n_q(self) -> int:
        return 2 * self.n_booms * self.modes_per_boom

    def as_dict(self) -> dict:
        return {
            "n_booms": self.n_booms,
            "modes_per_boom": self.modes_per_boom,
            "gravity_gradient": self.gravity_gradient,
            "radiation": self.radiation,
            "damping": self.damping,
            "axial_stiffening": self.axial_stiffening,
        }

    @cached_property
    def symbols(self) -> ModelSymbols:
        return ModelSymbols.for_model(self)


def _syms(names: list[str]) -> list[sp.Symbol]:
    return [sp.Symbol(n, real=True) for n in names]


@dataclass(frozen=True)
class BoomSymbols:
    """Symbols of boom i (1-based index ``i``); units in brackets."""

    i: int
    beta: sp.Symbol  # azimuth in the spacecraft plane from x [rad]
    gamma: sp.Symbol  # elevation above the spacecraft plane [rad] (the report: 0)
    ltip: sp.Symbol  # distance from C to the tip (balloon centre) [m]
    b: sp.Symbol  # ∫ x φ dm [kg^½ m], Eq. (35)
    J: sp.Symbol  # ∫ x² dm [kg m²], Eq. (36)
    k: sp.Symbol  # ∫ EI φ''² dx = ω_i² [s⁻²], Eq. (39)
    G: sp.Symbol  # ∫ [ρ(ℓ²−x²)/2 + Mℓ] φ'² dx [–], Eq. (39)
    C: sp.Symbol  # modal damping coefficient [s⁻¹], Eq. (88)
    phi: sp.Symbol  # φ_i(ℓ_i) [kg^-½], Eq. (72)
    rb: sp.Symbol  # balloon radius [m]
    crd: sp.Symbol  # coefficient of diffuse reflection [–]
    qv: sp.Symbol  # q_{2i−1}: modal coordinate along n_i (in-plane) [m kg^½]
    qw: sp.Symbol  # q_{2i}: modal coordinate along w_i (out of plane) [m kg^½]
    pv: sp.Symbol
    pw: sp.Symbol


@dataclass(frozen=True)
class ModelSymbols:
    q: list
    p: list
    omega: list
    dp: list  # ṗ (accelerations), appear only while Lagrange's equations are formed
    domega: list
    theta: list
    quat: list
    dcm: sp.Matrix  # l_rc: [ℓ], body components of the orbital axes a, b, c (columns)
    t: sp.Symbol
    nu: sp.Symbol  # sunlit fraction ν ∈ [0, 1]
    sun: list  # s_b: body components of the Sun → Earth line, [L]ŝ (Eq. 71), an intermediate
    globals_: list  # the global parameters, in parameter-vector order
    booms: list = field(default_factory=list)
    hub: dict = field(default_factory=dict)

    @classmethod
    def for_model(cls, m: ModelDescription) -> ModelSymbols:
        n = m.n_q
        q = _syms([f"q{k}" for k in range(1, n + 1)])
        p = _syms([f"p{k}" for k in range(1, n + 1)])
        booms = []
        for i in range(1, m.n_booms + 1):
            names = ["beta", "gamma", "ltip", "b", "J", "k", "G", "C", "phi", "rb", "crd"]
            s = dict(zip(names, _syms([f"{nm}{i}" for nm in names]), strict=True))
            booms.append(
                BoomSymbols(
                    i=i, **s, qv=q[2 * i - 2], qw=q[2 * i - 1], pv=p[2 * i - 2], pw=p[2 * i - 1]
                )
            )
        hub = dict(
            zip(
                ["xx", "yy", "zz", "xy", "xz", "yz"],
                _syms(["Jxxo", "Jyyo", "Jzzo", "Jxyo", "Jxzo", "Jyzo"]),
                strict=True,
            )
        )
        glob = _syms(
            [
                "Omega",
                "n_E",
                "psi0",
                "incl",
                "lambda_N",
                "alpha",
                "lambda_E0",
                "I_c",
                "eps_G",
                "eps_A",
            ]
        )
        dcm = sp.Matrix(3, 3, _syms([f"l{r}{c}" for r in "123" for c in "123"]))
        return cls(
            q=q,
            p=p,
            omega=_syms(["wx", "wy", "wz"]),
            dp=_syms([f"dp{k}" for k in range(1, n + 1)]),
            domega=_syms(["dwx", "dwy", "dwz"]),
            theta=_syms(["theta1", "theta2", "theta3"]),
            quat=_syms(["e0", "e1", "e2", "e3"]),
            dcm=dcm,
            t=sp.Symbol("t", real=True),
            nu=sp.Symbol("nu", real=True),
            sun=_syms(["s_bx", "s_by", "s_bz"]),
            globals_=glob,
            booms=booms,
            hub=hub,
        )

    def glob(self, name: str) -> sp.Symbol:
        return next(s for s in self.globals_ if s.name == name)

    @property
    def parameters(self) -> list[sp.Symbol]:
        """The parameter vector, in order: globals, hub inertia, then boom by boom."""
        out = list(self.globals_) + list(self.hub.values())
        for bm in self.booms:
            out += [bm.beta, bm.gamma, bm.ltip, bm.b, bm.J, bm.k, bm.G, bm.C, bm.phi, bm.rb, bm.crd]
        return out


# Units of every parameter, by name stem (the parameter vector carries SI numbers).
PARAMETER_DOCS = {
    "Omega": ("rad/s", "orbital rate Ω = sqrt(μ/R_c³)"),
    "n_E": ("rad/s", "rate of the Sun's ecliptic longitude, n_E (0 when the Sun is held)"),
    "psi0": ("rad", "argument of latitude ψ at t = 0"),
    "incl": ("rad", "orbit inclination i to the equator"),
    "lambda_N": ("rad", "longitude of the ascending node λ_N"),
    "alpha": ("rad", "obliquity of the ecliptic α"),
    "lambda_E0": ("rad", "ecliptic longitude λ_E of the Sun→Earth line at t = 0"),
    "I_c": ("N/m²", "solar flux over the speed of light, I/c"),
    "eps_G": ("–", "1 to include the gravity-gradient potential V_G, 0 to drop it"),
    "eps_A": ("–", "1 to include the axial-force term of V_EL (Eq. 39), 0 to drop it"),
    "Jxxo": ("kg m²", "hub moment of inertia about x"),
    "Jyyo": ("kg m²", "hub moment of inertia about y"),
    "Jzzo": ("kg m²", "hub moment of inertia about z"),
    "Jxyo": ("kg m²", "hub product of inertia ∫xy dm"),
    "Jxzo": ("kg m²", "hub product of inertia ∫xz dm"),
    "Jyzo": ("kg m²", "hub product of inertia ∫yz dm"),
    "beta": ("rad", "boom azimuth β_i in the spacecraft plane, from x"),
    "gamma": ("rad", "boom elevation γ_i above the spacecraft plane (0 in the report)"),
    "ltip": ("m", "distance from C to the boom tip"),
    "b": ("kg^½ m", "modal integral b_i = ∫ x φ dm (Eq. 35)"),
    "J": ("kg m²", "boom-and-balloon inertia J_i = ∫ x² dm (Eq. 36)"),
    "k": ("s⁻²", "modal stiffness k_i = ∫ EI φ''² dx = ω_i² (Eq. 39)"),
    "G": ("–", "axial-force integral G_i = ∫ [ρ(ℓ²−x²)/2 + Mℓ] φ'² dx (Eq. 39)"),
    "C": ("s⁻¹", "modal damping C_i = 2ζ_iω_i(1 − M_iφ_i(ℓ_i)²) (Eq. 88)"),
    "phi": ("kg^-½", "mode shape at the tip φ_i(ℓ_i)"),
    "rb": ("m", "balloon radius"),
    "crd": ("–", "balloon coefficient of diffuse reflection c_rd"),
}


def parameter_doc(name: str) -> tuple[str, str]:
    """(unit, meaning) of a parameter by its name (``b2`` → the doc of ``b``)."""
    if name in PARAMETER_DOCS:
        return PARAMETER_DOCS[name]
    return PARAMETER_DOCS[name.rstrip("0123456789")]
