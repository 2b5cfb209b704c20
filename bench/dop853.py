"""DOP853 against CVODES: a case (Case 1 by default), integration only, at equal tolerances.

    .venv/bin/python bench/dop853.py [--case case1] [--orbits 20] [--repeat 5] [--rtol 1e-9]
                                     [--atol 1e-12] [--error-orbits 4]

In one process, the case (20 orbits, output every 10 s) is integrated ``--repeat`` times by each
of ``lzeebe.Cvodes``, ``lzeebe.Dop853`` and ``lzeebe.Dop853(max_step_s=10)`` (the steps capped
at the output spacing), interleaved, after one warm-up run each (the C of dop853 is compiled on
first use). Printed per integrator: the median (and minimum) of ``Integration.wall_s`` (the
integration loop: no table, no files), the accepted steps, the evaluations of f, and the error
against a reference (``lzeebe.Cvodes(rtol=1e-13, atol=1e-16)``) over the first ``--error-orbits``
orbits (default 4, before Case 1's tumbling turns chaotic), two ways:

* scaled: max over instants and components of |x − x_ref| / max_t |x_ref| (each component
  relative to its own largest magnitude over those orbits);
* vector: max over instants and components of |x − x_ref| / max |x_ref| (relative to the
  largest magnitude of the whole state, the quaternion's ≈ 1).

Benchmarks print figures; never tests.
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np
from _common import machine_line

import lzeebe


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="case1")
    ap.add_argument("--orbits", type=float, default=20.0)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=1e-12)
    ap.add_argument("--error-orbits", type=float, default=4.0)
    args = ap.parse_args()
    print(machine_line(f"median of {args.repeat} in one process"))

    sc = lzeebe.load_scenario(args.case, [f"run.orbits={args.orbits}"])
    craft = lzeebe.Spacecraft.from_scenario(sc)
    model = lzeebe.load_model(sc.n_booms, sc.run.attitude)
    euler = lzeebe.load_model(sc.n_booms, "euler", keys=["dcm", "jac_f_x"])
    x0 = lzeebe.initial_state(craft, model, euler)
    schedule = lzeebe.SunlitSchedule.for_spacecraft(craft)
    p = craft.parameter_vector(model.parameters)

    integrators = {
        "cvodes": lzeebe.Cvodes(rtol=args.rtol, atol=args.atol),
        "dop853": lzeebe.Dop853(rtol=args.rtol, atol=args.atol),
        "dop853 max_step_s=10": lzeebe.Dop853(rtol=args.rtol, atol=args.atol, max_step_s=10.0),
    }
    results, walls = {}, {name: [] for name in integrators}
    for name, integ in integrators.items():  # warm-up (and the compile of dop853.c)
        results[name] = integ.integrate(model, p, x0, schedule)
        assert results[name].finished, results[name].stopped_reason
    for _ in range(args.repeat):
        for name, integ in integrators.items():
            walls[name].append(integ.integrate(model, p, x0, schedule).wall_s)

    ref = lzeebe.Cvodes(rtol=1e-13, atol=1e-16).integrate(model, p, x0, schedule)
    n = int(np.searchsorted(ref.t, args.error_orbits * craft.orbital_period_s, side="right"))
    xr = ref.x[:n]
    scale = np.max(np.abs(xr), axis=0)
    scale = np.where(scale > 0, scale, 1.0)

    print(
        f"{args.case}, {args.orbits:g} orbits ({len(schedule.t_out)} output instants), rtol "
        f"{args.rtol:g}, atol {args.atol:g}; error against CVODES 1e-13/1e-16 over the first "
        f"{args.error_orbits:g} orbits"
    )
    print(
        f"{'integrator':22s} {'median s':>9s} {'min s':>7s} {'steps':>7s} {'f evals':>8s} "
        f"{'scaled err':>10s} {'vector err':>10s}"
    )
    for name, out in results.items():
        d = np.abs(out.x[:n] - xr)
        print(
            f"{name:22s} {statistics.median(walls[name]):9.4f} {min(walls[name]):7.4f} "
            f"{out.steps:7d} {out.rhs_evaluations:8d} {np.max(d / scale):10.2e} "
            f"{np.max(d) / np.max(np.abs(xr)):10.2e}"
        )


if __name__ == "__main__":
    main()
