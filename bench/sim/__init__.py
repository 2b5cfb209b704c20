"""The integration benchmark behind ``bench/simulate.py``, one concern per module.

Every module uses lzeebe's public names only (``import lzeebe``).

- ``config``: the sweeps (quick / full) and the targets;
- ``cases``: the generated models; one comparison case (scenario, spacecraft, schedule, x0);
- ``point``: the record of one timed run;
- ``runtime_drivers``: this runtime's integrators, CVODES and RK4-Gill, timed;
- ``lambdify_route``: SymPy ``lambdify`` + SciPy ``solve_ivp(DOP853)``, built and timed;
- ``rhs_check``: the lambdified ẋ against the generated f, and the cost of one evaluation;
- ``accuracy``: errors against the reference, the Pareto front, "at equal accuracy";
- ``compare``: one case, end to end (horizon, reference, sweeps, errors);
- ``full_run``: the full 20-orbit case1 against the 1 s target;
- ``report``: the printed tables.
"""
