"""The run plots: ``angles.png``, ``angular_velocity.png``, ``tip_deflections.png`` and
``jacobi.png`` against time in orbits, shadow intervals shaded.

Plots are drawn on :class:`matplotlib.figure.Figure` objects directly (no pyplot, no global
backend state), so this is safe to call from worker threads; matplotlib is imported lazily.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .outputs import _as_table, _atomic_write

__all__ = ["PLOT_FILES", "plot_run"]

#: File names written by :func:`plot_run`, in the order it returns them.
PLOT_FILES = ("angles.png", "angular_velocity.png", "tip_deflections.png", "jacobi.png")

# --------------------------------------------------------------------------------------------

_FIGSIZE = (9.0, 5.5)
_FIGSIZE_TALL = (9.0, 7.0)
_DPI = 110
_SHADOW_STYLE = {"color": "0.6", "alpha": 0.25, "linewidth": 0, "zorder": 0}


def _column(columns: Sequence[str], data: np.ndarray, name: str) -> np.ndarray:
    return data[:, columns.index(name)]


def _boom_count(columns: Sequence[str]) -> int:
    n = 0
    while f"tip_v{n + 1}_m" in columns and f"tip_w{n + 1}_m" in columns:
        n += 1
    return n


class _Plotter:
    """Shared layout for the four figures (time axis, shadow shading, titles, saving)."""

    def __init__(self, name: str, t_orb: np.ndarray, shadows: list[tuple[float, float]]):
        self.name = name
        self.t = t_orb
        finite = t_orb[np.isfinite(t_orb)]
        self.span = (float(finite.min()), float(finite.max())) if finite.size else None
        if self.span is not None and self.span[1] > self.span[0]:
            lo, hi = self.span
            shadows = [(max(a, lo), min(b, hi)) for a, b in shadows if b > lo and a < hi]
            self.xlim: tuple[float, float] | None = (lo, hi)
        else:
            self.xlim = None
        self.shadows = [(a, b) for a, b in shadows if b > a]
        self.marker = "o" if t_orb.size == 1 else None

    def figure(self, nrows: int, title: str, tall: bool = False):
        from matplotlib.figure import Figure

        fig = Figure(figsize=_FIGSIZE_TALL if tall else _FIGSIZE, dpi=_DPI, layout="constrained")
        axes = fig.subplots(nrows, 1, sharex=True, squeeze=False)[:, 0]
        fig.suptitle(f"{self.name}: {title}")
        for k, ax in enumerate(axes):
            for m, (a, b) in enumerate(self.shadows):
                label = "shadow" if (k == 0 and m == 0) else None
                ax.axvspan(a, b, label=label, **_SHADOW_STYLE)
            ax.grid(True, alpha=0.4)
            if self.xlim is not None:
                ax.set_xlim(*self.xlim)
        axes[-1].set_xlabel("time [orbits]")
        return fig, axes

    def line(self, ax, y: np.ndarray, label: str | None = None, **kw) -> None:
        ax.plot(self.t, y, label=label, marker=self.marker, linewidth=1.1, **kw)

    @staticmethod
    def legend(ax) -> None:
        handles, labels = ax.get_legend_handles_labels()
        if handles:
            ax.legend(
                handles,
                labels,
                loc="upper left",
                bbox_to_anchor=(1.01, 1.0),
                fontsize="small",
                framealpha=0.9,
            )

    @staticmethod
    def save(fig, path: Path) -> Path:
        _atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=_DPI))
        return path


def plot_run(
    out_dir: Path,
    name: str,
    columns: Sequence[str],
    data: np.ndarray,
    orbital_period_s: float,
    shadow_intervals: Sequence[tuple[float, float]],
) -> list[Path]:
    """Write the four run plots into ``out_dir`` and return their paths (order of PLOT_FILES).

    ``columns``/``data`` are as in ``trajectory.csv`` (columns looked up by name, the boom count
    taken from the ``tip_v{i}_m``/``tip_w{i}_m`` columns); ``shadow_intervals`` are
    ``(t_enter_s, t_exit_s)`` pairs. Time is shown in orbits, ``t_s / orbital_period_s``. Data with
    zero or one rows gives (nearly empty) plots rather than an error.
    """
    out_dir = Path(out_dir)
    columns = list(columns)
    period = float(orbital_period_s)
    if not (math.isfinite(period) and period > 0.0):
        raise ValueError(f"orbital_period_s must be positive and finite, got {orbital_period_s!r}")
    table = _as_table(columns, data)
    n_booms = _boom_count(columns)
    needed = [
        "t_s",
        "theta1_rad",
        "theta2_rad",
        "theta3_rad",
        "omega_x_rad_s",
        "omega_y_rad_s",
        "omega_z_rad_s",
        "jacobi_J",
    ]
    missing = [c for c in needed if c not in columns]
    if missing:
        raise ValueError(f"plot_run: missing columns {missing}")
    shadows = [
        (float(a) / period, float(b) / period)
        for a, b in shadow_intervals
        if math.isfinite(float(a)) and math.isfinite(float(b))
    ]

    def col(nm: str) -> np.ndarray:
        return _column(columns, table, nm)

    p = _Plotter(str(name), col("t_s") / period, shadows)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []

    # Angles (unwrapped), one panel each: theta1 may run through whole turns while the others stay
    # small, so a shared axis would flatten them.
    fig, axes = p.figure(3, "attitude angles", tall=True)
    for k, ax in enumerate(axes, start=1):
        p.line(ax, np.degrees(col(f"theta{k}_rad")), color=f"C{k - 1}")
        ax.set_ylabel(rf"$\theta_{k}$ [deg]")
    p.legend(axes[0])
    paths.append(p.save(fig, out_dir / PLOT_FILES[0]))

    fig, axes = p.figure(3, "angular velocity (body components)", tall=True)
    for k, (ax, comp) in enumerate(zip(axes, "xyz", strict=True)):
        p.line(ax, np.degrees(col(f"omega_{comp}_rad_s")), color=f"C{k}")
        ax.set_ylabel(rf"$\omega_{comp}$ [deg/s]")
    p.legend(axes[0])
    paths.append(p.save(fig, out_dir / PLOT_FILES[1]))

    fig, axes = p.figure(2, "boom tip deflections")
    for i in range(1, n_booms + 1):
        p.line(axes[0], col(f"tip_v{i}_m"), label=f"boom {i}", color=f"C{i - 1}")
        p.line(axes[1], col(f"tip_w{i}_m"), label=f"boom {i}", color=f"C{i - 1}")
    axes[0].set_ylabel("tip deflection v [m]")
    axes[1].set_ylabel("tip deflection w [m]")
    if n_booms == 0:
        axes[0].text(0.5, 0.5, "no booms", transform=axes[0].transAxes, ha="center")
    p.legend(axes[0])
    paths.append(p.save(fig, out_dir / PLOT_FILES[2]))

    fig, axes = p.figure(2, "Jacobi integral h")
    h = col("jacobi_J")
    p.line(axes[0], h, color="C0")
    axes[0].set_ylabel("h [J]")
    axes[0].ticklabel_format(axis="y", useOffset=False)
    finite = h[np.isfinite(h)]
    h0 = float(finite[0]) if finite.size else math.nan
    if math.isfinite(h0) and h0 != 0.0:
        p.line(axes[1], (h - h0) / abs(h0), color="C3")
        axes[1].set_ylabel(r"$(h - h_0)/|h_0|$ [-]")
    else:
        p.line(axes[1], h - h0, color="C3")
        axes[1].set_ylabel(r"$h - h_0$ [J]")
    p.legend(axes[0])
    paths.append(p.save(fig, out_dir / PLOT_FILES[3]))

    return paths
