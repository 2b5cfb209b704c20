"""What every benchmark in bench/ shares: the machine line and the timing helpers.

Imported as ``_common`` by the scripts in bench/ (run as ``python bench/<name>.py``, which puts
bench/ on sys.path) and by the ``sim`` package.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
from importlib import metadata
from pathlib import Path

import numpy as np

VERSIONED = ("numpy", "scipy", "sympy", "casadi")


def cpu_name() -> str:
    """The CPU's model name from /proc/cpuinfo, or "?" where there is none."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "?"


def load_average() -> str:
    """The 1, 5 and 15 min load averages, as "0.12, 0.34, 0.56"."""
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def package_versions() -> str:
    """The installed versions of the numerical packages, as "numpy 2.0, scipy 1.14, ..."."""
    return ", ".join(f"{name} {metadata.version(name)}" for name in VERSIONED)


def machine_line(note: str = "") -> str:
    """One line: architecture, nproc, CPU, load average, Python and package versions; `note`
    (say, the number of repeats) appended after a semicolon."""
    line = (
        f"machine: {platform.machine()}, nproc {os.cpu_count()}, {cpu_name()}; "
        f"load average {load_average()}; python {platform.python_version()}, "
        f"{package_versions()}"
    )
    return f"{line}; {note}" if note else line


def repeat_timed(run, repeat: int):
    """run() → (result, wall s). Returns (the last result, the median wall time, the number of
    runs): over `repeat` runs, more (up to 15) while they total under 0.5 s, and only one if the
    first takes over 10 s."""
    walls, out = [], None
    while True:
        out, wall = run()
        walls.append(wall)
        n = len(walls)
        if (n == 1 and wall > 10.0) or (n >= repeat and (sum(walls) >= 0.5 or n >= 15)):
            return out, statistics.median(walls), n


def per_call_s(fn, n: int = 2000) -> float:
    """Seconds per call of fn(), over n calls after one warm-up call."""
    fn()
    w0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - w0) / n


def timed(fn):
    """run(n): the seconds that n calls of fn() take."""

    def run(n):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        return time.perf_counter() - t0

    return run


def median_time(run, repeat: int, budget: float = 0.2) -> np.ndarray:
    """(median, min) seconds per evaluation over repeats; run(n) does n evaluations, → seconds.
    n is first grown until one run(n) takes about `budget` seconds."""
    n = 1
    while True:
        dt = run(n)
        if dt >= budget / 4 or n >= 1 << 24:
            break
        n *= 4 if dt < budget / 40 else 2
    n = max(1, int(n * budget / max(dt, 1e-9)))
    per = [run(n) / n for _ in range(repeat)]
    return np.array([statistics.median(per), min(per)])
