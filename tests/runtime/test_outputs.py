"""Tests for lzeebe.runtime.outputs (atomic files, trajectory.csv layout, JSON),
lzeebe.runtime.trajectory (the columns) and lzeebe.runtime.plots."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import lzeebe
from lzeebe.runtime import outputs
from lzeebe.runtime.outputs import (
    atomic_write_json,
    atomic_write_text,
    read_trajectory_csv,
    write_trajectory_csv,
)
from lzeebe.runtime.plots import PLOT_FILES, plot_run
from lzeebe.runtime.trajectory import trajectory_columns

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PERIOD = 5990.0

# The list of interface.md, "What a run leaves behind", for three booms, in order.
INTERFACE_COLUMNS_3 = [
    "t_s",
    "theta1_rad",
    "theta2_rad",
    "theta3_rad",
    "omega_x_rad_s",
    "omega_y_rad_s",
    "omega_z_rad_s",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
    "q6",
    "q1_rate",
    "q2_rate",
    "q3_rate",
    "q4_rate",
    "q5_rate",
    "q6_rate",
    "tip_v1_m",
    "tip_w1_m",
    "tip_v2_m",
    "tip_w2_m",
    "tip_v3_m",
    "tip_w3_m",
    "in_shadow",
    "jacobi_J",
]


def synthetic(n_rows: int, n_booms: int = 3, seed: int = 0) -> tuple[list[str], np.ndarray]:
    cols = trajectory_columns(n_booms)
    rng = np.random.default_rng(seed)
    data = rng.standard_normal((n_rows, len(cols))) * 10.0 ** rng.uniform(-12, 6, len(cols))
    t = np.linspace(0.0, 3.0 * PERIOD, n_rows)
    data[:, cols.index("t_s")] = t
    data[:, cols.index("in_shadow")] = (np.sin(2 * np.pi * t / PERIOD) > 0.6).astype(float)
    data[:, cols.index("jacobi_J")] = -1.234e3 * (1.0 + 1e-9 * np.sin(t / 100.0))
    return cols, data


def tmp_files(directory):
    return sorted(p.name for p in directory.iterdir() if p.name.endswith(".tmp"))


# ---- columns ------------------------------------------------------------------------------


def test_columns_three_booms_match_interface():
    assert trajectory_columns(3) == INTERFACE_COLUMNS_3
    assert lzeebe.trajectory_columns is trajectory_columns
    assert lzeebe.read_trajectory_csv is read_trajectory_csv


def test_columns_four_booms():
    cols = trajectory_columns(4)
    assert len(cols) == 7 + 8 + 8 + 8 + 2
    assert cols[:7] == INTERFACE_COLUMNS_3[:7]
    assert cols[7:15] == [f"q{k}" for k in range(1, 9)]
    assert cols[15:23] == [f"q{k}_rate" for k in range(1, 9)]
    assert cols[23:31] == [f"tip_{c}{i}_m" for i in range(1, 5) for c in "vw"]
    assert cols[-2:] == ["in_shadow", "jacobi_J"]
    assert len(set(cols)) == len(cols)


@pytest.mark.parametrize("bad", [-1, 2.5, True])
def test_columns_reject_bad_count(bad):
    with pytest.raises(ValueError):
        trajectory_columns(bad)


# ---- CSV ----------------------------------------------------------------------------------


def test_csv_round_trip_full_precision(tmp_path):
    cols, data = synthetic(50)
    data[3, 1] = 0.1 + 0.2  # 0.30000000000000004
    data[4, 2] = np.nextafter(1.0, 2.0)
    data[5, 3] = 5e-324
    data[6, 4] = -1.7976931348623157e308
    data[7, 5] = math.nan
    data[8, 6] = math.inf
    path = tmp_path / "trajectory.csv"
    write_trajectory_csv(path, cols, data)
    cols2, data2 = read_trajectory_csv(path)
    assert cols2 == cols
    assert data2.shape == data.shape
    # bit-for-bit, NaN included
    np.testing.assert_array_equal(data2.view(np.uint64), data.view(np.uint64))
    assert path.read_text().splitlines()[0] == ",".join(cols)
    assert tmp_files(tmp_path) == []


def test_csv_in_shadow_is_integer(tmp_path):
    cols, data = synthetic(20)
    path = tmp_path / "trajectory.csv"
    write_trajectory_csv(path, cols, data)
    j = cols.index("in_shadow")
    flags = [line.split(",")[j] for line in path.read_text().splitlines()[1:]]
    assert set(flags) <= {"0", "1"} and "0" in flags and "1" in flags


@pytest.mark.parametrize("n_rows", [0, 1])
def test_csv_zero_and_one_rows(tmp_path, n_rows):
    cols, data = synthetic(n_rows)
    path = tmp_path / "trajectory.csv"
    write_trajectory_csv(path, cols, data)
    cols2, data2 = read_trajectory_csv(path)
    assert cols2 == cols
    assert data2.shape == (n_rows, len(cols))
    np.testing.assert_array_equal(data2, data)


def test_csv_rejects_wrong_width(tmp_path):
    cols, data = synthetic(3)
    with pytest.raises(ValueError):
        write_trajectory_csv(tmp_path / "x.csv", cols, data[:, :-1])
    assert not (tmp_path / "x.csv").exists()


# ---- atomic writes ------------------------------------------------------------------------


def _failing_replace(*args, **kwargs):
    raise OSError("simulated failure in os.replace")


def test_atomic_text_write_and_overwrite(tmp_path):
    path = tmp_path / "a.txt"
    atomic_write_text(path, "first\n")
    atomic_write_text(path, "second ü\n")
    assert path.read_text(encoding="utf-8") == "second ü\n"
    assert tmp_files(tmp_path) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX permission bits")
def test_atomic_write_honours_umask(tmp_path):
    path = tmp_path / "perm.txt"
    atomic_write_text(path, "x")
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def test_atomic_failure_new_file_absent(tmp_path, monkeypatch):
    path = tmp_path / "new.json"
    monkeypatch.setattr(outputs.os, "replace", _failing_replace)
    with pytest.raises(OSError, match="simulated"):
        atomic_write_json(path, {"a": 1})
    assert not path.exists()
    assert list(tmp_path.iterdir()) == []


def test_atomic_failure_keeps_old_content(tmp_path, monkeypatch):
    path = tmp_path / "old.txt"
    atomic_write_text(path, "old content\n")
    monkeypatch.setattr(outputs.os, "replace", _failing_replace)
    with pytest.raises(OSError):
        atomic_write_text(path, "new content that must not appear\n")
    cols, data = synthetic(5)
    with pytest.raises(OSError):
        write_trajectory_csv(path, cols, data)
    assert path.read_text() == "old content\n"
    assert [p.name for p in tmp_path.iterdir()] == ["old.txt"]


def test_atomic_failure_during_write(tmp_path):
    """An exception while producing the content (not at the rename) also leaves no trace."""
    path = tmp_path / "obj.json"
    atomic_write_json(path, {"v": 1})
    with pytest.raises(TypeError):
        atomic_write_json(path, {"v": object()})
    assert json.loads(path.read_text()) == {"v": 1}
    assert tmp_files(tmp_path) == []


def test_plot_failure_leaves_no_temp(tmp_path, monkeypatch):
    cols, data = synthetic(10)
    monkeypatch.setattr(outputs.os, "replace", _failing_replace)
    with pytest.raises(OSError):
        plot_run(tmp_path, "fail", cols, data, PERIOD, [])
    assert list(tmp_path.iterdir()) == []


# ---- JSON ---------------------------------------------------------------------------------


def test_json_nan_inf_and_numpy(tmp_path):
    obj = {
        "nan": math.nan,
        "inf": math.inf,
        "ninf": -np.inf,
        "np_nan": np.float64("nan"),
        "f32": np.float32(0.5),
        "f64": np.float64(0.1),
        "i64": np.int64(7),
        "bool": np.bool_(True),
        "arr": np.array([[1.0, np.nan], [np.inf, 2.0]]),
        "iarr": np.arange(3),
        "tuple": (1, np.float64(2.5)),
        "nested": {"x": [np.float64(np.nan), {"y": np.int32(-3)}]},
        "none": None,
        "str": "θ",
    }
    path = tmp_path / "summary.json"
    atomic_write_json(path, obj)
    text = path.read_text(encoding="utf-8")
    assert "NaN" not in text and "Infinity" not in text
    back = json.loads(text)
    assert back == {
        "nan": None,
        "inf": None,
        "ninf": None,
        "np_nan": None,
        "f32": 0.5,
        "f64": 0.1,
        "i64": 7,
        "bool": True,
        "arr": [[1.0, None], [None, 2.0]],
        "iarr": [0, 1, 2],
        "tuple": [1, 2.5],
        "nested": {"x": [None, {"y": -3}]},
        "none": None,
        "str": "θ",
    }
    assert isinstance(back["bool"], bool) and isinstance(back["i64"], int)
    assert text.startswith("{\n  ")  # indent=2
    assert text.endswith("\n")


# ---- plots --------------------------------------------------------------------------------


def assert_pngs(paths, out_dir):
    assert [p.name for p in paths] == list(PLOT_FILES)
    for p in paths:
        assert p.parent == out_dir
        raw = p.read_bytes()
        assert len(raw) > 1000
        assert raw[:8] == PNG_SIGNATURE
    assert tmp_files(out_dir) == []


def test_plot_run_normal(tmp_path):
    cols, data = synthetic(400)
    paths = plot_run(tmp_path, "case 1", cols, data, PERIOD, [])
    assert_pngs(paths, tmp_path)


def test_plot_run_with_shadow(tmp_path):
    cols, data = synthetic(400, n_booms=4)
    shadows = [
        (-100.0, 300.0),
        (0.4 * PERIOD, 0.75 * PERIOD),
        (1.4 * PERIOD, 1.75 * PERIOD),
        (10 * PERIOD, 11 * PERIOD),
    ]
    out = tmp_path / "nested" / "dir"
    paths = plot_run(out, "case 2b", cols, data, PERIOD, shadows)
    assert_pngs(paths, out)


@pytest.mark.parametrize("n_rows", [0, 1, 2])
def test_plot_run_degenerate(tmp_path, n_rows):
    cols, data = synthetic(n_rows)
    paths = plot_run(tmp_path, "tiny", cols, data, PERIOD, [(0.0, 100.0)])
    assert_pngs(paths, tmp_path)


def test_plot_run_nonfinite_and_zero_jacobi(tmp_path):
    cols, data = synthetic(50)
    data[:, cols.index("jacobi_J")] = 0.0
    data[10, 1] = math.nan
    paths = plot_run(tmp_path, "odd", cols, data, PERIOD, [])
    assert_pngs(paths, tmp_path)


def test_plot_run_overwrites(tmp_path):
    cols, data = synthetic(30)
    plot_run(tmp_path, "a", cols, data, PERIOD, [])
    paths = plot_run(tmp_path, "b", cols, data, PERIOD, [])
    assert_pngs(paths, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(PLOT_FILES)


def test_plot_run_bad_period(tmp_path):
    cols, data = synthetic(5)
    with pytest.raises(ValueError):
        plot_run(tmp_path, "x", cols, data, 0.0, [])


def test_no_pyplot_or_sympy_imported(tmp_path):
    """plot_run works without pyplot (no global backend state) and pulls in no sympy."""
    code = (
        "import sys\n"
        "import numpy as np\n"
        "from lzeebe.runtime.plots import plot_run\n"
        "from lzeebe.runtime.trajectory import trajectory_columns\n"
        "cols = trajectory_columns(3)\n"
        "data = np.zeros((3, len(cols))); data[:, 0] = [0.0, 1.0, 2.0]\n"
        f"plot_run({str(tmp_path)!r}, 'x', cols, data, 10.0, [(0.5, 1.5)])\n"
        "mods = ('matplotlib.pyplot', 'sympy', 'lzeebe.derivation')\n"
        "bad = [m for m in mods if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
