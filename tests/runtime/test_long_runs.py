"""Long runs (lzeebe.runtime.run, schedule, outputs): rows reach trajectory.csv as they are
computed, a killed run leaves only complete rows, memory and the work per orbit do not grow with
the run's length (counted, not timed), and streaming changes no number."""

import json
import os
import signal
import subprocess
import sys
import time
import tracemalloc

import numpy as np
import pytest

import lzeebe
from lzeebe.runtime import ephemeris, schedule

LZEEBE = [sys.executable, "-m", "lzeebe"]


def test_streamed_run_equals_the_in_memory_run_bit_for_bit(tmp_path):
    sc = lzeebe.load_scenario("case1", ["run.orbits=3"])
    mem = lzeebe.simulate(sc)
    disk = lzeebe.simulate(sc, out=tmp_path / "d")
    assert disk.in_memory is None  # bounded memory: the table stays on disk
    assert len(disk.integration.t) == 1 and disk.integration.rows == len(mem.array)
    np.testing.assert_array_equal(disk.array, mem.array)
    for key in (
        "steps",
        "rhs_evaluations",
        "max_tip_deflection_m",
        "jacobi_relative_drift",
        "final_theta_rad",
        "shadow_entries",
        "quaternion_norm_drift",
        "t_end_s",
    ):
        assert disk.summary[key] == mem.summary[key], key
    written = json.loads((tmp_path / "d" / "summary.json").read_text())
    assert {"output_wall_s", "csv_wall_s", "plot_wall_s"} <= set(written)


def test_rows_reach_the_sink_about_one_orbit_at_a_time():
    sc = lzeebe.load_scenario("case1", ["run.orbits=4"])
    craft = lzeebe.Spacecraft.from_scenario(sc)
    model = lzeebe.load_model(3, "quaternion")
    euler = lzeebe.load_model(3, "euler", keys=["dcm", "jac_f_x"])
    sched = lzeebe.SunlitSchedule.for_spacecraft(craft)
    blocks = []
    per_orbit = int(np.ceil(craft.orbital_period_s / sc.run.output_step_s))
    for integ in (lzeebe.Cvodes(), lzeebe.RK4Gill(rtol=1e-7, atol=1e-10)):
        blocks.clear()
        res = integ.integrate(
            model,
            craft.parameter_vector(model.parameters),
            lzeebe.initial_state(craft, model, euler),
            sched,
            sink=lambda t, x, nu: blocks.append(len(t)),
            block_rows=per_orbit,
        )
        assert res.finished
        assert sum(blocks) == len(sched.t_out) == res.rows
        assert all(per_orbit <= b <= 2 * per_orbit for b in blocks[:-1]), blocks
        assert len(res.t) == 1  # the states were not kept


def _count_shadow_samples(monkeypatch):
    counted = {"n": 0}
    real = ephemeris.shadow_function

    def counting(geom, t):
        counted["n"] += np.size(t)
        return real(geom, t)

    monkeypatch.setattr(ephemeris, "shadow_function", counting)
    return counted


def _work_before(sched, t_stop):
    """(shadow samples, output instants handled) until the segment ending past t_stop."""
    grid = 0
    for seg in sched.segments():
        grid += len(seg.grid)
        if seg.tb > t_stop:
            break
    return grid


def test_work_before_orbit_5_does_not_depend_on_the_run_length(monkeypatch):
    counted = _count_shadow_samples(monkeypatch)
    craft = lzeebe.Spacecraft.from_scenario(lzeebe.load_scenario("case1"))
    period = craft.orbital_period_s
    work = {}
    for orbits in (200, 2000, 20000):
        counted["n"] = 0
        sched = lzeebe.SunlitSchedule.for_spacecraft(craft, t_end_s=orbits * period)
        grid = _work_before(sched, 5 * period)
        work[orbits] = (counted["n"], grid)
    # one search window ahead of the run, whatever its length (was: the whole run first)
    assert work[200] == work[2000] == work[20000], work
    samples, grid = work[200]
    assert samples < 3 * 400 * schedule.SEARCH_WINDOW_ORBITS
    assert grid <= 6 * period / 10.0 + 40  # the output instants to the end of orbit 6, and ends


def test_windowed_shadow_search_finds_what_one_search_finds():
    craft = lzeebe.Spacecraft.from_scenario(lzeebe.load_scenario("case1"))
    period = craft.orbital_period_s
    t_end = 250.0 * period  # three windows
    sched = lzeebe.SunlitSchedule.for_spacecraft(craft, t_end_s=t_end)
    windowed = list(sched.intervals)
    whole = [
        iv
        for iv in ephemeris.shadow_intervals(craft.geometry, 0.0, t_end + period)
        if iv[0] < t_end
    ]
    assert len(windowed) == len(whole) > 200
    np.testing.assert_allclose(np.array(windowed), np.array(whole), rtol=0, atol=1e-8)


@pytest.mark.slow
def test_memory_does_not_grow_with_the_run(tmp_path):
    peaks = []
    lzeebe.simulate(lzeebe.load_scenario("case2b", ["run.orbits=1"]), out=tmp_path / "warm")
    for orbits in (5, 40):
        sc = lzeebe.load_scenario("case2b", [f"run.orbits={orbits}"])
        tracemalloc.start()
        lzeebe.simulate(sc, out=tmp_path / f"o{orbits}")
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    # an in-memory table of 40 orbits alone would be 8× that of 5 orbits
    assert peaks[1] < 1.5 * peaks[0], peaks


def test_a_killed_run_leaves_complete_rows_and_says_it_died(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [*LZEEBE, "simulate", "case1", "--orbits", "2000", "--out", str(out), "--quiet"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    csv = out / "trajectory.csv"
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            if csv.exists() and csv.stat().st_size > 400_000:  # a few orbits' blocks
                break
            time.sleep(0.05)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    text = csv.read_text()
    assert text.endswith("\n")  # complete rows only
    lines = text.splitlines()
    header = lines[0].split(",")
    assert header == lzeebe.trajectory_columns(3)
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    assert rows.shape[1] == len(header) and len(rows) > 1000
    assert np.all(np.diff(rows[:, 0]) > 0)  # the last row is a complete, later instant
    assert not (out / "summary.json").exists()
    with pytest.raises(lzeebe.IncompleteRunError, match="no summary.json"):
        lzeebe.read_run(out)
    shown = subprocess.run([*LZEEBE, "show", str(out)], capture_output=True, text=True)
    assert shown.returncode == 1
    assert "stopped before it finished" in shown.stderr and "Traceback" not in shown.stderr
    assert f"{len(rows)} complete rows" in shown.stderr


def test_read_run_gives_back_what_simulate_wrote(tmp_path):
    sc = lzeebe.load_scenario("case2b", ["run.orbits=0.3"])
    run = lzeebe.simulate(sc, out=tmp_path / "r")
    back = lzeebe.read_run(tmp_path / "r")
    assert back.scenario == sc
    assert back.summary == json.loads((tmp_path / "r" / "summary.json").read_text())
    np.testing.assert_array_equal(back.array, run.array)
    with pytest.raises(lzeebe.OutputError, match="no params.json"):
        lzeebe.read_run(tmp_path)
