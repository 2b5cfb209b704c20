"""The run plots: ``angles.png``, ``angular_velocity.png``, ``tip_deflections.png`` and
``jacobi.png`` against time in orbits, shadow intervals shaded.

Plots are drawn on :class:`matplotlib.figure.Figure` objects directly (no pyplot, no global
backend state), so this is safe to call from worker threads; matplotlib is imported lazily.
A run draws them in a helper process (:mod:`lzeebe.runtime.plot_process`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .outputs import _as_table, _atomic_write

__all__ = ["PLOT_FILES", "Envelope", "plot_envelope", "plot_run"]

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


class Envelope:
    """What the plots need of a trajectory, gathered block by block in bounded memory.

    Up to ``raw_limit`` rows are kept as they are (the plot draws every instant); past that the
    rows are binned over [0, t_end] into ``bins`` equal spans holding each column's minimum and
    maximum, drawn as a band: the figure holds no more points than it has pixels across, and no
    peak disappears.
    """

    def __init__(self, columns: Sequence[str], t_end_s: float, bins: int = 1200, raw_limit=4000):
        self.columns = list(columns)
        self.t_end = float(t_end_s)
        self.bins, self.raw_limit = int(bins), int(raw_limit)
        self._raw: list[np.ndarray] | None = []
        self._raw_rows = 0
        self.lo = self.hi = self.t_lo = self.t_hi = None
        self.first: np.ndarray | None = None

    @classmethod
    def of_table(cls, columns: Sequence[str], data: np.ndarray, **kw) -> Envelope:
        table = _as_table(list(columns), data)
        t_end = float(table[-1, 0]) if len(table) else 0.0
        env = cls(columns, t_end, **kw)
        env.add(table)
        return env

    def add(self, block: np.ndarray) -> None:
        block = _as_table(self.columns, block)
        if not len(block):
            return
        if self.first is None:
            self.first = block[0].copy()
        if self._raw is not None:
            self._raw.append(block.copy())
            self._raw_rows += len(block)
            if self._raw_rows <= self.raw_limit:
                return
            block, self._raw = np.vstack(self._raw), None
            n = len(self.columns)
            self.lo = np.full((self.bins, n), np.inf)
            self.hi = np.full((self.bins, n), -np.inf)
            self.t_lo = np.full(self.bins, np.inf)
            self.t_hi = np.full(self.bins, -np.inf)
        scale = self.bins / self.t_end if self.t_end > 0 else 0.0
        k = np.clip((block[:, 0] * scale).astype(np.int64), 0, self.bins - 1)
        np.minimum.at(self.lo, k, block)
        np.maximum.at(self.hi, k, block)
        np.minimum.at(self.t_lo, k, block[:, 0])
        np.maximum.at(self.t_hi, k, block[:, 0])

    @property
    def binned(self) -> bool:
        return self._raw is None

    def series(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(t, lo, hi): every row (lo is hi) or one per non-empty bin (t at its middle)."""
        if self._raw is not None:
            table = np.vstack(self._raw) if self._raw else np.empty((0, len(self.columns)))
            return table[:, 0], table, table
        full = np.isfinite(self.t_lo)
        return 0.5 * (self.t_lo[full] + self.t_hi[full]), self.lo[full], self.hi[full]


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
        self._figures: dict[tuple[int, bool], tuple] = {}  # layout → (figure, axes), reused
        self._shading: set = set()  # the shadow collections, kept when a figure is reused

    def figure(self, nrows: int, title: str, tall: bool = False):
        """A figure of ``nrows`` panels sharing the time axis. A figure of the same layout drawn
        before is reused, cleared of its curves: its axes, shading and tick objects stay, which
        halves what the second figure costs to draw (the pixels are the same)."""
        key = (nrows, tall)
        if key in self._figures:
            fig, axes = self._figures[key]
            for ax in axes:
                _clear(ax, keep=self._shading)
            fig.suptitle(f"{self.name}: {title}")
            return fig, axes
        from matplotlib.figure import Figure
        from matplotlib.ticker import MaxNLocator

        # Fixed margins (room on the right for the legend): a layout engine would cost more than
        # drawing the figure.
        fig = Figure(figsize=_FIGSIZE_TALL if tall else _FIGSIZE, dpi=_DPI)
        fig.subplots_adjust(left=0.1, right=0.85, bottom=0.09, top=0.92, hspace=0.12)
        axes = fig.subplots(nrows, 1, sharex=True, squeeze=False)[:, 0]
        fig.suptitle(f"{self.name}: {title}")
        for k, ax in enumerate(axes):
            if self.shadows:  # one collection per panel, however many shadow arcs
                self._shading.add(
                    ax.broken_barh(
                        [(a, b - a) for a, b in self.shadows],
                        (0, 1),
                        transform=ax.get_xaxis_transform(),
                        label="shadow" if k == 0 else None,
                        **_SHADOW_STYLE,
                    )
                )
            ax.yaxis.set_major_locator(MaxNLocator(5))  # ticks are most of a figure's cost
            ax.xaxis.set_major_locator(MaxNLocator(6, integer=True))
            ax.grid(True, alpha=0.4)
            if self.xlim is not None:
                ax.set_xlim(*self.xlim)
        axes[-1].set_xlabel("time [orbits]")
        self._figures[key] = (fig, axes)
        return fig, axes

    def line(self, ax, y, label: str | None = None, **kw) -> None:
        """A curve (``y`` an array) or, binned, a band between ``y = (lo, hi)``."""
        lo, hi = y
        if lo is hi:
            ax.plot(self.t, lo, label=label, marker=self.marker, linewidth=1.1, **kw)
        else:
            ax.fill_between(
                self.t,
                lo,
                hi,
                label=label,
                linewidth=0.6,
                edgecolor=kw.get("color"),
                facecolor=kw.get("color"),
                alpha=0.8,
            )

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
        _atomic_write(
            path,
            lambda fh: fig.savefig(fh, format="png", dpi=_DPI, pil_kwargs={"compress_level": 3}),
        )
        return path


def _clear(ax, keep: set) -> None:
    """Remove an axes' curves, bands, texts and legend (not the artists in ``keep``), and undo
    what a figure may have set on it, so that it draws as a fresh one would."""
    for artist in [*ax.lines, *ax.collections, *ax.texts]:
        if artist not in keep:
            artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()
    ax.set_ylabel("")
    ax.ticklabel_format(axis="y", useOffset=True)
    ax.relim()  # the data limits of what is left (the shading is drawn in axes coordinates)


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
    zero or one rows gives (nearly empty) plots rather than an error. A long table is drawn as
    min/max bands (:class:`Envelope`).
    """
    columns = list(columns)
    _check_columns(columns)
    envelope = Envelope.of_table(columns, _as_table(columns, data))
    return plot_envelope(out_dir, name, envelope, orbital_period_s, shadow_intervals)


def _check_columns(columns: list[str]) -> None:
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


class _Series:
    """The columns of an :class:`Envelope` as the figures take them: ``(lo, hi)`` pairs, the same
    array twice when every row is kept."""

    def __init__(self, envelope: Envelope):
        self.columns = envelope.columns
        self.first = envelope.first
        self.t, self._lo, self._hi = envelope.series()

    def __call__(self, name: str, scale=lambda v: v):
        j = self.columns.index(name)
        lo = scale(self._lo[:, j])
        return (lo, lo) if self._lo is self._hi else (lo, scale(self._hi[:, j]))


def _angles(p: _Plotter, col: _Series):
    # Angles (unwrapped), one panel each: theta1 may run through whole turns while the others stay
    # small, so a shared axis would flatten them.
    fig, axes = p.figure(3, "attitude angles", tall=True)
    for k, ax in enumerate(axes, start=1):
        p.line(ax, col(f"theta{k}_rad", np.degrees), color=f"C{k - 1}")
        ax.set_ylabel(rf"$\theta_{k}$ [deg]")
    p.legend(axes[0])
    return fig


def _rates(p: _Plotter, col: _Series):
    fig, axes = p.figure(3, "angular velocity (body components)", tall=True)
    for k, (ax, comp) in enumerate(zip(axes, "xyz", strict=True)):
        p.line(ax, col(f"omega_{comp}_rad_s", np.degrees), color=f"C{k}")
        ax.set_ylabel(rf"$\omega_{comp}$ [deg/s]")
    p.legend(axes[0])
    return fig


def _tips(p: _Plotter, col: _Series):
    n_booms = _boom_count(col.columns)
    fig, axes = p.figure(2, "boom tip deflections")
    for i in range(1, n_booms + 1):
        p.line(axes[0], col(f"tip_v{i}_m"), label=f"boom {i}", color=f"C{i - 1}")
        p.line(axes[1], col(f"tip_w{i}_m"), label=f"boom {i}", color=f"C{i - 1}")
    axes[0].set_ylabel("tip deflection v [m]")
    axes[1].set_ylabel("tip deflection w [m]")
    if n_booms == 0:
        axes[0].text(0.5, 0.5, "no booms", transform=axes[0].transAxes, ha="center")
    p.legend(axes[0])
    return fig


def _jacobi(p: _Plotter, col: _Series):
    fig, axes = p.figure(2, "Jacobi integral h")
    p.line(axes[0], col("jacobi_J"), color="C0")
    axes[0].set_ylabel("h [J]")
    axes[0].ticklabel_format(axis="y", useOffset=False)
    j = col.columns.index("jacobi_J")
    h0 = float(col.first[j]) if col.first is not None else math.nan
    if math.isfinite(h0) and h0 != 0.0:
        p.line(axes[1], col("jacobi_J", lambda v: (v - h0) / abs(h0)), color="C3")
        axes[1].set_ylabel(r"$(h - h_0)/|h_0|$ [-]")
    else:
        p.line(axes[1], col("jacobi_J", lambda v: v - h0), color="C3")
        axes[1].set_ylabel(r"$h - h_0$ [J]")
    p.legend(axes[0])
    return fig


#: What draws each file, in the order of PLOT_FILES (the two of each layout follow each other, so
#: the second reuses the first's figure).
_FIGURES = dict(zip(PLOT_FILES, (_angles, _rates, _tips, _jacobi), strict=True))


def _plotter(
    name: str, envelope: Envelope, orbital_period_s: float, shadow_intervals
) -> tuple[_Plotter, _Series]:
    period = float(orbital_period_s)
    if not (math.isfinite(period) and period > 0.0):
        raise ValueError(f"orbital_period_s must be positive and finite, got {orbital_period_s!r}")
    _check_columns(envelope.columns)
    shadows = [
        (float(a) / period, float(b) / period)
        for a, b in shadow_intervals
        if math.isfinite(float(a)) and math.isfinite(float(b))
    ]
    series = _Series(envelope)
    return _Plotter(str(name), series.t / period, shadows), series


def plot_envelope(
    out_dir: Path,
    name: str,
    envelope: Envelope,
    orbital_period_s: float,
    shadow_intervals: Sequence[tuple[float, float]],
    files: Sequence[str] = PLOT_FILES,
) -> list[Path]:
    """The run plots of what an :class:`Envelope` gathered (see :func:`plot_run`): the four,
    or those of ``files`` (names from PLOT_FILES), in the order of PLOT_FILES."""
    unknown = sorted(set(files) - set(PLOT_FILES))
    if unknown:
        raise ValueError(f"plot_envelope: unknown plot files {unknown}; known: {PLOT_FILES}")
    out_dir = Path(out_dir)
    p, series = _plotter(name, envelope, orbital_period_s, shadow_intervals)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [
        p.save(draw(p, series), out_dir / file) for file, draw in _FIGURES.items() if file in files
    ]


# --------------------------------------------------------------------------------------------
# Warming up (in the helper process of plot_process)
# --------------------------------------------------------------------------------------------


def _warm_matplotlib() -> None:
    """Pay matplotlib's first-use costs (its import, the fonts, the mathtext parser, the PNG
    encoder) on a throwaway figure like the run's, before the run's data arrives."""
    import io

    p = _Plotter("warm-up", np.array([0.0, 1.0]), [(0.2, 0.4)])
    fig, axes = p.figure(2, "warm-up")
    curve = np.array([0.0, 1.0])
    p.line(axes[0], (curve, curve + 1.0), label="band", color="C0")
    p.line(axes[1], (curve, curve), label="curve", color="C1")
    axes[0].set_ylabel(r"$\theta_1$ [deg]")
    p.legend(axes[0])
    fig.savefig(io.BytesIO(), format="png", dpi=20, pil_kwargs={"compress_level": 3})
