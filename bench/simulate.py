"""Time the integration of the 3-boom equations three ways, each against a tight reference run.

    .venv/bin/python bench/simulate.py [--quick] [--repeat 3]

Routes, side by side in one process, on the same scenarios, segments and output grid:

(a) this runtime: ``lzeebe.Cvodes`` (CVODES on the generated, compiled f and ∂f/∂x), in its
    default quaternion form (also the Euler form, and BDF in the full sweep);
(b) what a user would otherwise do: SymPy ``lambdify`` (NumPy, cse=True) of the derived [A_dyn],
    {Q*; N*} and θ̇ = [Θ]⁻¹(ω − Ωℓ_c) in Euler angles, ẋ = numpy.linalg.solve, integrated by
    ``scipy.integrate.solve_ivp(method="DOP853")`` segment by segment between the shadow
    switches (accepted steps are counted by a subclass of DOP853 that only adds a counter);
(c) the runtime's RK4-Gill (``lzeebe.RK4Gill``, step doubling; fixed steps as well).

Accuracy: the largest error over the output instants of p, ω, q and [ℓ] against a reference run
(CVODES at rtol 1e-13), each group divided by the reference's largest magnitude in that group.
The horizons keep the Euler form away from θ1 = ±90° and the reference converged: case2b over
2 orbits, case1 up to the first output instant where the reference has |θ1| > 60°.
"At equal accuracy": for each lambdify point, the runtime's time at the same error, interpolated
log-log on its (error, time) front. Also the full 20-orbit case1 at rtol 1e-9 against the 1 s
target. Benchmarks print figures; they are never tests.

This script is the command line; the benchmark itself is the package bench/sim/ (see its
__init__ for the modules). It uses lzeebe's public names only (``import lzeebe``).
"""

from __future__ import annotations

import argparse
import time

from _common import load_average, machine_line
from sim.cases import load_models, make_case
from sim.compare import compare, comparison_case
from sim.config import Sweep, sweep
from sim.full_run import case1_full
from sim.lambdify_route import build_lambdify
from sim.rhs_check import check_rhs


def parse_args(argv=None) -> Sweep:
    """--quick and --repeat → the sweep to run."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sweeps, case2b only")
    ap.add_argument("--repeat", type=int, default=3, help="repeats of each timed run (median)")
    args = ap.parse_args(argv)
    return sweep(args.quick, args.repeat)


def build_routes():
    """Load the generated models and build the lambdify route; print what was built."""
    quat, euler = load_models()
    print(f"generated model: {quat.folder.name}, backend {quat.backend}")
    lam_rhs, t_derive, t_lambdify = build_lambdify(euler)
    print(
        f"lambdify route, one-off build: lzeebe.derive(3) {t_derive:.1f} s, "
        f"substitution + lambdify(cse=True) {t_lambdify:.1f} s"
    )
    return quat, euler, lam_rhs


def main(argv=None):
    """The whole benchmark: machine, build, ẋ check, each case, the full case1."""
    sw = parse_args(argv)
    w_start = time.perf_counter()
    print(machine_line())
    quat, euler, lam_rhs = build_routes()
    # The two right-hand sides must be the same equations (generated/ may be stale).
    probe = make_case("case2b", quat, euler)
    check_rhs(lam_rhs, euler, probe)
    period = probe.period
    for name in sw.cases:
        compare(comparison_case(name, quat, euler, period), quat, euler, lam_rhs, sw)
    case1_full(quat, euler, 5)
    print(
        f"\nbenchmark wall time {time.perf_counter() - w_start:.0f} s; load average "
        f"{load_average()}"
    )


if __name__ == "__main__":
    main()
