"""What a run leaves behind (interface.md, "What a run leaves behind").

* :func:`atomic_write_text`, :func:`atomic_write_json`: every file is written to a temporary file in
  the destination directory, flushed and fsynced, then moved into place with :func:`os.replace`, so
  the final name only ever holds a complete old file or a complete new one. On failure the
  temporary file is removed.
* :func:`trajectory_columns`, :func:`write_trajectory_csv`, :func:`read_trajectory_csv`: the
  ``trajectory.csv`` layout (header row, one row per output instant, floats at full double
  precision, ``in_shadow`` as 0/1).
* :func:`plot_run`: ``angles.png``, ``angular_velocity.png``, ``tip_deflections.png`` and
  ``jacobi.png`` against time in orbits, shadow intervals shaded. Plots are drawn on
  :class:`matplotlib.figure.Figure` objects directly (no pyplot, no global backend state), so this
  is safe to call from worker threads.

This module depends on numpy and (lazily, inside :func:`plot_run`) matplotlib only.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import secrets
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

__all__ = [
    "PLOT_FILES",
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "plot_run",
    "read_trajectory_csv",
    "to_jsonable",
    "trajectory_columns",
    "write_trajectory_csv",
]

#: File names written by :func:`plot_run`, in the order it returns them.
PLOT_FILES = ("angles.png", "angular_velocity.png", "tip_deflections.png", "jacobi.png")

_TMP_SUFFIX = ".tmp"


# --------------------------------------------------------------------------------------------
# Atomic writes
# --------------------------------------------------------------------------------------------


def _temp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(6)}{_TMP_SUFFIX}")


def _fsync_dir(directory: Path) -> None:
    """Best effort: make the rename itself durable (not possible on every platform)."""
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _atomic_write(path: Path, write: Callable[[IO[bytes]], None]) -> None:
    """Call ``write(fileobj)`` on a fresh temporary file next to ``path``, then move it into place.

    The temporary file is created with mode 0o666 filtered by the process umask (like an ordinary
    ``open(..., "w")``), lives in the same directory (so :func:`os.replace` is atomic), and is
    removed if anything fails before the replace has happened.
    """
    path = Path(path)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        tmp = _temp_name(path)
        try:
            fd = os.open(tmp, flags, 0o666)
            break
        except FileExistsError:
            continue
    else:  # pragma: no cover - 48 random bits colliding 100 times
        raise FileExistsError(f"could not create a temporary file next to {path}")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    _fsync_dir(path.parent)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temp file in the same directory, fsync, replace)."""
    _atomic_write(Path(path), lambda fh: fh.write(data))


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` (UTF-8, newlines untranslated) to ``path`` atomically."""
    atomic_write_bytes(path, text.encode("utf-8"))


def to_jsonable(obj: Any) -> Any:
    """A copy of ``obj`` that :func:`json.dumps` accepts with ``allow_nan=False``.

    numpy scalars become Python scalars, arrays become (nested) lists, tuples become lists,
    :class:`~pathlib.Path` becomes ``str``, dataclass instances become dicts, and NaN / ±inf
    (Python or numpy) become ``None``. Anything else unknown is left for :mod:`json` to reject.
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, int):
        return int(obj)
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, dict):
        return {_json_key(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return to_jsonable(dataclasses.asdict(obj))
    return obj


def _json_key(key: Any) -> Any:
    if isinstance(key, np.generic):
        key = key.item()
    if isinstance(key, float) and not math.isfinite(key):
        return str(key)
    return key


def atomic_write_json(path: Path, obj: Any) -> None:
    """Write ``obj`` as indented JSON (strict; NaN/inf become ``null``) to ``path`` atomically."""
    text = json.dumps(to_jsonable(obj), indent=2, allow_nan=False, ensure_ascii=False)
    atomic_write_text(path, text + "\n")


# --------------------------------------------------------------------------------------------
# trajectory.csv
# --------------------------------------------------------------------------------------------


def trajectory_columns(n_booms: int) -> list[str]:
    """Column names of ``trajectory.csv`` for ``n_booms`` booms (two bending coordinates each)."""
    if isinstance(n_booms, bool) or int(n_booms) != n_booms or n_booms < 0:
        raise ValueError(f"n_booms must be a non-negative integer, got {n_booms!r}")
    n = int(n_booms)
    cols = ["t_s", "theta1_rad", "theta2_rad", "theta3_rad"]
    cols += ["omega_x_rad_s", "omega_y_rad_s", "omega_z_rad_s"]
    cols += [f"q{k}" for k in range(1, 2 * n + 1)]
    cols += [f"q{k}_rate" for k in range(1, 2 * n + 1)]
    for i in range(1, n + 1):
        cols += [f"tip_v{i}_m", f"tip_w{i}_m"]
    cols += ["in_shadow", "jacobi_J"]
    return cols


def _as_table(columns: Sequence[str], data: Any) -> np.ndarray:
    arr = np.asarray(data, dtype=float)
    ncol = len(columns)
    if arr.size == 0:
        return np.empty((0, ncol))
    if arr.ndim == 1:
        arr = arr.reshape(1, -1)
    if arr.ndim != 2 or arr.shape[1] != ncol:
        raise ValueError(f"data has shape {arr.shape}, expected (rows, {ncol}) for {ncol} columns")
    return arr


def _format_flag(v: float) -> str:
    return str(int(round(v))) if math.isfinite(v) else repr(v)


def write_trajectory_csv(path: Path, columns: list[str], data: np.ndarray) -> None:
    """Write ``trajectory.csv`` atomically: header row, then one row per instant.

    Floats are written with :func:`repr` (the shortest string that reads back to the same double,
    i.e. full precision); ``in_shadow`` is written as the integers 0/1.
    """
    columns = [str(c) for c in columns]
    for c in columns:
        if not c or any(ch in c for ch in ',"\r\n'):
            raise ValueError(f"invalid column name {c!r}")
    if len(set(columns)) != len(columns):
        raise ValueError("duplicate column names")
    table = _as_table(columns, data)
    formatted = []
    for j, name in enumerate(columns):
        values = table[:, j].tolist()
        fmt = _format_flag if name == "in_shadow" else repr
        formatted.append(list(map(fmt, values)))
    lines = [",".join(columns)]
    lines.extend(map(",".join, zip(*formatted, strict=True)))
    atomic_write_text(Path(path), "\n".join(lines) + "\n")


def read_trajectory_csv(path: Path | str) -> tuple[list[str], np.ndarray]:
    """Read a ``trajectory.csv``: the header and a float array of shape (rows, columns)."""
    text = Path(path).read_text(encoding="utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        raise ValueError(f"{path}: empty file, no header row")
    columns = [c.strip() for c in lines[0].split(",")]
    ncol = len(columns)
    rows = []
    for lineno, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        if len(fields) != ncol:
            raise ValueError(f"{path}:{lineno}: {len(fields)} fields, expected {ncol}")
        rows.append([float(f) for f in fields])
    data = np.array(rows, dtype=float) if rows else np.empty((0, ncol))
    return columns, data


# --------------------------------------------------------------------------------------------
# Plots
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
