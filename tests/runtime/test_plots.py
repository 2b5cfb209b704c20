"""Tests for lzeebe.runtime.plots beyond the files themselves (those are in test_outputs.py):
a reused figure draws what a fresh one would, and the helper process draws what this process
would, or hands the drawing back when it cannot."""

import io
import sys

import numpy as np
import pytest
from PIL import Image

from lzeebe.runtime import plot_process, plots
from lzeebe.runtime.plot_process import PlotHelpers
from lzeebe.runtime.trajectory import trajectory_columns

PERIOD = 5990.0


def table(n_rows: int, n_booms: int = 3) -> tuple[list[str], np.ndarray]:
    """Smooth curves with a different scale per column (a band when binned)."""
    cols = trajectory_columns(n_booms)
    t = np.linspace(0.0, 4.0 * PERIOD, n_rows)
    k = np.arange(len(cols))
    data = np.sin(np.outer(t / PERIOD, 1.0 + 0.37 * k) + k) * 10.0 ** (k % 5 - 2)
    data[:, cols.index("t_s")] = t
    data[:, cols.index("in_shadow")] = (np.sin(2 * np.pi * t / PERIOD) > 0.6).astype(float)
    data[:, cols.index("jacobi_J")] = -1.234e3 * (1.0 + 1e-9 * np.sin(t / 100.0))
    return cols, data


SHADOWS = [(0.4 * PERIOD, 0.75 * PERIOD), (1.4 * PERIOD, 1.75 * PERIOD)]


def pixels(path_or_bytes) -> np.ndarray:
    if isinstance(path_or_bytes, bytes):
        path_or_bytes = io.BytesIO(path_or_bytes)
    return np.asarray(Image.open(path_or_bytes))


def fresh(file: str, envelope: plots.Envelope, shadows) -> np.ndarray:
    """One figure drawn alone, on a plotter that has drawn nothing before."""
    p, series = plots._plotter("run", envelope, PERIOD, shadows)
    buf = io.BytesIO()
    plots._FIGURES[file](p, series).savefig(buf, format="png", dpi=plots._DPI)
    return pixels(buf.getvalue())


@pytest.mark.parametrize("n_rows", [1, 300, 9000])  # one point, every row, min/max bands
@pytest.mark.parametrize("shadows", [[], SHADOWS], ids=["sunlit", "shadow"])
def test_a_reused_figure_draws_the_same_pixels_as_a_fresh_one(tmp_path, n_rows, shadows):
    cols, data = table(n_rows)
    envelope = plots.Envelope.of_table(cols, data)
    assert envelope.binned == (n_rows > envelope.raw_limit)
    paths = plots.plot_envelope(tmp_path, "run", envelope, PERIOD, shadows)
    for path in paths:
        assert np.array_equal(pixels(path), fresh(path.name, envelope, shadows)), path.name


def test_the_second_figure_of_a_layout_reuses_the_first():
    cols, data = table(50)
    p, series = plots._plotter("run", plots.Envelope.of_table(cols, data), PERIOD, SHADOWS)
    first, second = plots._angles(p, series), plots._rates(p, series)
    assert first is second  # the same Figure object, cleared and drawn again
    assert plots._tips(p, series) is not first  # another layout, another figure


@pytest.mark.parametrize("processes", [1, 2])
def test_the_helper_draws_what_this_process_draws(tmp_path, processes):
    cols, data = table(5000)
    envelope = plots.Envelope.of_table(cols, data)
    helpers = PlotHelpers(processes)
    assert len(helpers.groups) == processes  # two: the helper and a fork of it draw at once
    proc = helpers.process
    by_helpers = helpers.draw(tmp_path / "helpers", "run", envelope, PERIOD, SHADOWS)
    assert proc.returncode == 0  # it drew them all, nothing was drawn here instead
    here = plots.plot_envelope(tmp_path / "here", "run", envelope, PERIOD, SHADOWS)
    assert [p.name for p in by_helpers] == list(plots.PLOT_FILES)
    for a, b in zip(by_helpers, here, strict=True):
        assert a.parent == tmp_path / "helpers"
        assert np.array_equal(pixels(a), pixels(b)), a.name


def test_the_plots_of_a_helper_that_died_are_drawn_here(tmp_path):
    cols, data = table(100)
    envelope = plots.Envelope.of_table(cols, data)
    helpers = PlotHelpers(2)
    helpers.process.kill()  # the helper died before the run ended
    helpers.process.wait()
    paths = helpers.draw(tmp_path, "run", envelope, PERIOD, SHADOWS)
    assert [p.name for p in paths] == list(plots.PLOT_FILES)
    assert all(p.stat().st_size > 1000 for p in paths)


_FORKS = """
import sys
from pathlib import Path
from lzeebe.runtime import plot_process, plots
from lzeebe.runtime.trajectory import trajectory_columns
import numpy as np

tmp = Path(sys.argv[1])
cols = trajectory_columns(3)
data = np.zeros((5, len(cols)))
data[:, 0] = np.arange(5.0)
envelope = plots.Envelope.of_table(cols, data)
groups = (plots.PLOT_FILES[:2], plots.PLOT_FILES[2:])
(tmp / "file").write_text("not a folder")
pid, fd = plot_process._fork_drawing((tmp / "file", "run", envelope, 5990.0, []), groups[1])
print(plot_process._fork_result(pid, fd))
paths = plot_process._draw_groups((tmp / "out", "run", envelope, 5990.0, []), groups)
print(",".join(p.name for p in paths))
"""


def test_a_forked_drawing_reports_its_failure_and_the_forks_draw_every_group(tmp_path):
    """In a helper-like process (not this one: pytest is not forked): a fork whose drawing
    fails (its folder is a file) says so, and the groups drawn by a fork and by the process
    itself come back in order."""
    import subprocess

    out = subprocess.run(
        [sys.executable, "-c", _FORKS, str(tmp_path)], capture_output=True, text=True, check=True
    )
    failed, names = out.stdout.split()
    assert failed == "None"
    assert names.split(",") == list(plots.PLOT_FILES)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(plots.PLOT_FILES)


def test_a_plotting_error_is_raised_here_not_lost_in_a_helper(tmp_path):
    cols, data = table(10)
    envelope = plots.Envelope.of_table(cols, data)
    helpers = PlotHelpers()
    with pytest.raises(ValueError, match="orbital_period_s"):
        helpers.draw(tmp_path, "run", envelope, -1.0, [])


def test_close_ends_an_unused_helper():
    helpers = PlotHelpers(2)
    proc = helpers.process
    helpers.close()
    assert proc.poll() is not None
    helpers.close()  # twice is fine


def test_a_helper_started_early_is_the_one_the_next_run_takes():
    plot_process.start_early()
    early = plot_process._early[0]
    helpers = PlotHelpers()
    assert helpers.process is early and not plot_process._early
    helpers.close()
    early.wait()
    plot_process.start_early()
    plot_process._early[0].kill()  # one that died is not taken: a new one starts
    helpers = PlotHelpers()
    assert helpers.process is not None and helpers.process.poll() is None
    assert not plot_process._early
    helpers.close()


def test_plot_envelope_draws_a_subset_and_refuses_an_unknown_name(tmp_path):
    cols, data = table(10)
    envelope = plots.Envelope.of_table(cols, data)
    paths = plots.plot_envelope(tmp_path, "run", envelope, PERIOD, [], files=["jacobi.png"])
    assert [p.name for p in paths] == ["jacobi.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["jacobi.png"]
    with pytest.raises(ValueError, match="unknown plot files"):
        plots.plot_envelope(tmp_path, "run", envelope, PERIOD, [], files=["x.png"])


def test_the_helper_imports_no_more_than_the_plots_need(tmp_path):
    """The helper starts while the run integrates: it must not pull in the integrators, SciPy,
    CasADi or SymPy (lzeebe's public names are imported lazily)."""
    import subprocess

    code = (
        "import sys\n"
        "import lzeebe.runtime.plots, lzeebe.runtime.plot_process\n"
        "heavy = ('scipy', 'casadi', 'sympy', 'pandas', 'lzeebe.runtime.run')\n"
        "print([m for m in heavy if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "[]"


def test_the_command_line_can_start_the_helper_before_numpy_is_imported():
    """``lzeebe simulate`` starts the helper first, so that it warms up while the command line
    imports NumPy, SciPy and CasADi: plot_process needs only the standard library."""
    import subprocess

    code = "import sys\nimport lzeebe.runtime.plot_process\nprint('numpy' in sys.modules)\n"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == "False"


def test_an_early_helper_nothing_took_is_stopped():
    plot_process.start_early()
    early = plot_process._early[0]
    plot_process.stop_early()
    assert early.poll() is not None and not plot_process._early
    plot_process.stop_early()  # none left: a no-op
