"""Every use of lzeebe by the integration benchmark, in one place.

The rest of the ``sim`` package imports lzeebe only through this module. Three things here are
not lzeebe's public API and are marked ``INTERNAL``; each says what a public call would need:

1. ``load_models``: replaces ``runtime.model.check_manifest`` by a no-op to load a generated/
   that the manifest check refuses (stale against derivation/);
2. ``segments`` and ``shadow_nu``: the private ``runtime.simulate._segments`` and ``_nu``
   (integration boundaries, shadow intervals, the illumination factor ν);
3. ``rk4gill_fixed_steps``: replaces ``runtime.simulate.rk4gill_integrate`` by a partial with
   ``adaptive=False`` so that ``integrate_rk4gill`` takes fixed steps of ``rk4_step_s``.
"""

from __future__ import annotations

import contextlib
import functools

from lzeebe.manifest import REPO_ROOT
from lzeebe.runtime import model as rt_model
from lzeebe.runtime import simulate as rt
from lzeebe.runtime.params import euler_from_dcm
from lzeebe.runtime.scenario import load_scenario

SCENARIOS = REPO_ROOT / "scenarios"

# ---- public API, re-exported -------------------------------------------------------------------

Resolved = rt.Resolved
resolve = rt.resolve
run_duration_s = rt.run_duration_s
output_times = rt.output_times
initial_state = rt.initial_state
integrate_cvodes = rt.integrate_cvodes
integrate_rk4gill = rt.integrate_rk4gill
simulate = rt.simulate
ode_function = rt_model.ode_function
__all__ = [
    "SCENARIOS",
    "Resolved",
    "derive_3_booms",
    "euler_from_dcm",
    "initial_state",
    "integrate_cvodes",
    "integrate_rk4gill",
    "load_models",
    "load_scenario",
    "ode_function",
    "output_times",
    "resolve",
    "rk4gill_fixed_steps",
    "run_duration_s",
    "segments",
    "shadow_nu",
    "simulate",
]


def derive_3_booms():
    """``derive(ModelDescription(3))``; lzeebe.derivation is imported here, on first use, so that
    the caller's timing of the lambdify route's build includes that import."""
    from lzeebe.derivation.derive import derive
    from lzeebe.derivation.model import ModelDescription

    return derive(ModelDescription(3))


# ---- INTERNAL 1: monkeypatching runtime.model.check_manifest -----------------------------------


def load_models():
    """The generated quaternion and Euler models; if the manifest check refuses them (say,
    derivation/ was edited since generated/ was made), say so and time generated/ as it is: the
    agreement check shows whether its equations are those the derivation gives now.

    INTERNAL: ``rt_model.check_manifest`` is swapped for a no-op around the second load. A public
    replacement: ``load_model(..., check=False)`` (or ``verify_manifest=False``) that loads
    generated/ as it is."""
    try:
        return rt.load_model(3, "quaternion"), rt.load_model(3, "euler")
    except rt_model.ModelError as exc:
        print(f"note: load_model refused generated/ ({exc})\n  → timing generated/ as it is.")
    keep = rt_model.check_manifest
    rt_model.check_manifest = lambda *args, **kwargs: None
    try:
        return rt.load_model(3, "quaternion"), rt.load_model(3, "euler")
    finally:
        rt_model.check_manifest = keep


# ---- INTERNAL 2: private names of runtime.simulate ---------------------------------------------


def segments(res: Resolved, t_end: float):
    """(bounds, intervals): the integration boundaries in [0, t_end] (shadow switches, chunks)
    and the shadow intervals, exactly as ``simulate()`` integrates.

    INTERNAL: ``rt._segments``. A public replacement: e.g. ``segments(res, t_end)`` or a
    ``RunPlan`` (t_out, bounds, intervals, x0) that ``integrate_*`` accept."""
    return rt._segments(res, t_end)


def shadow_nu(res: Resolved, intervals, t: float) -> float:
    """The illumination factor ν at t (0 in shadow or without radiation, else 1), as the
    runtime's integrators use it for the segment containing t.

    INTERNAL: ``rt._nu``. A public replacement: e.g. ``illumination(res, intervals, t)``, or the
    plan above giving ν per segment."""
    return rt._nu(res, intervals, t)


# ---- INTERNAL 3: monkeypatching runtime.simulate.rk4gill_integrate -----------------------------


@contextlib.contextmanager
def rk4gill_fixed_steps():
    """Within the block, ``integrate_rk4gill`` takes fixed steps h = ``[run] rk4_step_s`` (its own
    ν and breakpoints otherwise unchanged).

    INTERNAL: ``rt.rk4gill_integrate`` (the name ``integrate_rk4gill`` calls) is swapped for
    ``functools.partial(..., adaptive=False)``. A public replacement: a ``[run]`` setting such as
    ``rk4_adaptive = false``, or an ``adaptive=`` argument of ``integrate_rk4gill``."""
    keep = rt.rk4gill_integrate
    rt.rk4gill_integrate = functools.partial(keep, adaptive=False)
    try:
        yield
    finally:
        rt.rk4gill_integrate = keep
