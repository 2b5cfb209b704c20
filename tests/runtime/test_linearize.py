"""``lzeebe linearize``: the Jacobian's frequencies against the rigid theory of equations.md §9
(computed here from the boom data, independently of the generated inertia), the boom modes, the
static deflection, and the CLI's handling of a bad file."""

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from lzeebe.runtime.linearize import linearize, run_command
from lzeebe.runtime.modes import boom_mode
from lzeebe.runtime.scenario import load_scenario, orbital_rate_rad_s

ROOT = Path(__file__).resolve().parents[2]
CASE2A = ROOT / "scenarios" / "case2a.toml"
STIFF = ["booms.EI_N_m2=5e6", "environment.damping=false"]


def inertia_xyz(s: dict) -> tuple[float, float, float]:
    """Ix, Iy, Iz of the undeformed spacecraft in the orbital axes, from the scenario alone."""
    h = s["hub"]["inertia_kg_m2"]
    ix, iy, iz = h["xx"], h["yy"], h["zz"]
    for b in s["booms"]:
        r0, ell = b["root_radius_m"], b["length_m"]
        j = (
            b["mass_per_length_kg_m"] * ((r0 + ell) ** 3 - r0**3) / 3
            + b["tip_mass_kg"] * (r0 + ell) ** 2
        )
        beta = math.radians(b["angle_deg"])
        ix += j * math.sin(beta) ** 2
        iy += j * math.cos(beta) ** 2
        iz += j
    return ix, iy, iz


def rigid_out_of_plane(ix, iy, iz, omega) -> list[float]:
    """Roots ω of ω⁴ − ω²Ω²(1 + 3k1 + k1k3) + 4Ω⁴k1k3 = 0 (s = iω), ascending."""
    k1, k3 = (iz - ix) / iy, (iz - iy) / ix
    b = 1 + 3 * k1 + k1 * k3
    d = math.sqrt(b * b - 16 * k1 * k3)
    return [omega * math.sqrt((b - d) / 2), omega * math.sqrt((b + d) / 2)]


def all_entries(out: dict) -> list[dict]:
    """Oscillatory modes and non-oscillatory eigenvalues, each with its frequency |Im λ|."""
    rows = [dict(m, w=m["omega_rad_s"]) for m in out["modes"]]
    return rows + [dict(m, w=abs(m["eigenvalue"][1])) for m in out["non_oscillatory"]]


def most(out: dict, group: str, n: int = 1) -> list[dict]:
    """The n entries with the largest share of `group`, by frequency."""
    rows = sorted(all_entries(out), key=lambda m: -m["shares"][group])[:n]
    return sorted(rows, key=lambda m: m["w"])


@pytest.fixture(scope="module")
def nominal():
    s = load_scenario(CASE2A)
    return s, linearize(s)


def test_stiff_out_of_plane_matches_rigid_theory_and_pitch_is_neutral():
    s = load_scenario(CASE2A, STIFF)
    out = linearize(s)
    omega = orbital_rate_rad_s(s)
    ix, iy, iz = inertia_xyz(s)
    rig = out["rigid_reference"]
    assert rig["Ix_kg_m2"] == pytest.approx(ix, rel=1e-9)
    assert rig["Iy_kg_m2"] == pytest.approx(iy, rel=1e-9)
    assert rig["Iz_kg_m2"] == pytest.approx(iz, rel=1e-9)
    expected = rigid_out_of_plane(ix, iy, iz, omega)
    got = [m["w"] for m in most(out, "yaw_roll", 2)]
    assert got == pytest.approx(expected, rel=1e-4)
    for m in most(out, "yaw_roll", 2):
        assert m["shares"]["yaw_roll"] > 0.99
        assert m["label"].startswith("roll/yaw")
    # equal booms: Ix = Iy, no pitch stiffness from gravity gradient
    (pitch,) = most(out, "pitch")
    assert pitch["shares"]["pitch"] > 0.99
    assert math.hypot(*pitch["eigenvalue"]) < 1e-3 * omega
    # stiff booms: the clamped boom frequencies, ×√(10⁶)
    w_boom = boom_mode(25.0, 0.04, 5e6, 1.5, 0.0).omega_rad_s
    booms = [m for m in out["modes"] if abs(m["omega_rad_s"] / w_boom - 1) < 1e-3]
    assert len(booms) == 3
    assert all(m["damping_ratio"] == pytest.approx(0.0, abs=1e-9) for m in out["modes"])


def test_stiff_pitch_with_unequal_hub_matches_rigid_theory():
    hub = ["hub.inertia_kg_m2.xx=8", "hub.inertia_kg_m2.yy=40", "hub.inertia_kg_m2.zz=48"]
    s = load_scenario(CASE2A, STIFF + hub)
    out = linearize(s)
    omega = orbital_rate_rad_s(s)
    ix, iy, iz = inertia_xyz(s)
    assert iy - ix == pytest.approx(32.0)
    (pitch,) = most(out, "pitch")
    assert pitch["label"] == "pitch"
    assert pitch["w"] == pytest.approx(math.sqrt(3 * omega**2 * (iy - ix) / iz), rel=1e-4)
    assert out["rigid_reference"]["pitch"]["omega_rad_s"] == pytest.approx(pitch["w"], rel=1e-4)
    got = [m["w"] for m in most(out, "yaw_roll", 2)]
    assert got == pytest.approx(rigid_out_of_plane(ix, iy, iz, omega), rel=1e-4)


def test_stiff_pitch_unstable_when_vertical_axis_has_the_larger_moment():
    hub = ["hub.inertia_kg_m2.xx=40", "hub.inertia_kg_m2.yy=8", "hub.inertia_kg_m2.zz=48"]
    s = load_scenario(CASE2A, STIFF + hub)
    out = linearize(s)
    omega = orbital_rate_rad_s(s)
    ix, iy, iz = inertia_xyz(s)
    unstable = [m for m in out["non_oscillatory"] if m["kind"] == "real (unstable)"]
    assert len(unstable) == 1
    assert unstable[0]["label"] == "pitch"
    rate = math.sqrt(3 * omega**2 * (ix - iy) / iz)
    assert unstable[0]["eigenvalue"][0] == pytest.approx(rate, rel=1e-4)


def test_nominal_equilibrium_is_the_static_deflection(nominal):
    s, out = nominal
    eq = out["equilibrium"]
    assert eq["residual_norm"] < 1e-12 * eq["initial_residual_norm"]
    st = eq["state"]
    omega = orbital_rate_rad_s(s)
    assert st["wz"] == pytest.approx(omega, rel=1e-9)
    for k in ("theta1", "theta2", "theta3", "wx", "wy"):
        assert abs(st[k]) < 1e-9
    # in-plane load of the gravity gradient, −3Ω² cosβ sinβ per unit mass and length along the
    # boom: q_{2i−1} ≈ −3Ω² cosβ sinβ b / k (the axial force and centrifugal terms shift it
    # slightly); no out-of-plane deflection
    for i, b in enumerate(s["booms"]):
        mode = boom_mode(b["length_m"], b["mass_per_length_kg_m"], b["EI_N_m2"], 1.5, 0.0)
        beta = math.radians(b["angle_deg"])
        q = -3 * omega**2 * math.cos(beta) * math.sin(beta) * mode.b / mode.k
        assert st[f"q{2 * i + 1}"] == pytest.approx(q, rel=0.02, abs=1e-9)
        assert abs(st[f"q{2 * i + 2}"]) < 1e-12
    assert abs(st["q3"]) > 0.05  # booms 2 and 3 are bent, by some 6.6 cm at the tip


def test_nominal_boom_and_coupled_frequencies(nominal):
    s, out = nominal
    w_modal = 0.0235115
    assert out["boom_modal_omega_rad_s"] == pytest.approx([w_modal] * 3, rel=1e-6)
    modes = out["modes"]
    near = [m for m in modes if abs(m["omega_rad_s"] / w_modal - 1) < 0.03]
    assert len(near) == 3
    assert all(m["label"].startswith("boom") for m in near)
    # boom modes keep 1 − Mφ(ℓ)² = 0.1367 of the boom's damping ratio (equations.md §5)
    for m in near:
        assert m["damping_ratio"] == pytest.approx(0.01 * 0.136731, rel=0.03)
    # the three modes whose boom bending carries the hub along (no net angular momentum about
    # x, y, z): ω ≈ ω_boom / √(1 − Σ b² n²/I), far above the clamped frequency
    ix, iy, iz = inertia_xyz(s)
    b2 = boom_mode(25.0, 0.04, 5.0, 1.5, 0.0).b ** 2
    sin2 = [math.sin(math.radians(b["angle_deg"])) ** 2 for b in s["booms"]]
    expect = sorted(
        [
            w_modal / math.sqrt(1 - b2 * sum(sin2) / ix),
            w_modal / math.sqrt(1 - b2 * (3 - sum(sin2)) / iy),
            w_modal / math.sqrt(1 - 3 * b2 / iz),
        ]
    )
    high = sorted(m["omega_rad_s"] for m in modes if m["omega_rad_s"] > 3 * w_modal)
    assert high == pytest.approx(expect, rel=0.01)
    # flexibility barely moves the out-of-plane attitude frequencies
    omega = orbital_rate_rad_s(s)
    got = [m["w"] for m in most(out, "yaw_roll", 2)]
    assert got == pytest.approx(rigid_out_of_plane(ix, iy, iz, omega), rel=1e-3)


def test_nominal_pitch_is_far_below_the_deformed_inertia_rigid_estimate(nominal):
    """§9: putting the deformed inertia into the rigid pitch formula overstates it ~tenfold."""
    s, out = nominal
    (pitch,) = most(out, "pitch")
    omega = orbital_rate_rad_s(s)
    assert pitch["label"] == "pitch"
    assert 1e-3 * omega < pitch["w"] < 0.1 * omega
    deformed = out["rigid_with_deformed_inertia"]["pitch"]["omega_rad_s"]
    assert deformed > 5 * pitch["w"]
    assert out["rigid_reference"]["pitch"]["omega_rad_s"] == 0.0


def test_run_command_prints_table_and_writes_strict_json(tmp_path, capsys):
    path = tmp_path / "lin.json"
    args = argparse.Namespace(scenario=str(CASE2A), set=[], json=str(path))
    assert run_command(args) == 0
    text = capsys.readouterr().out
    assert "oscillatory modes" in text and "rigid reference" in text and "nu = 0" in text
    data = json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(f"{c} in JSON"))
    assert len(data["modes"]) == 9
    assert {"omega_rad_s", "period_s", "period_orbits", "damping_ratio", "label", "shape"} <= set(
        data["modes"][0]
    )


def test_run_command_bad_override(capsys):
    args = argparse.Namespace(scenario=str(CASE2A), set=["booms.EI_N_m2=-1"], json=None)
    assert run_command(args) == 2
    err = capsys.readouterr().err
    assert "case2a.toml" in err and "EI_N_m2" in err


def test_cli_bad_file_exits_2_without_traceback(tmp_path):
    bad = tmp_path / "broken.toml"
    bad.write_text("[orbit]\naltitude_m = 750e3\n[[booms]]\nangle_deg = 0.0\nlenght_m = 25\n")
    exe = Path(sys.executable).with_name("lzeebe")
    cmd = (
        [str(exe)]
        if exe.exists()
        else [sys.executable, "-c", "from lzeebe.cli import main; main()"]
    )
    res = subprocess.run([*cmd, "linearize", str(bad)], capture_output=True, text=True)
    assert res.returncode == 2
    assert str(bad) in res.stderr
    assert "lenght_m" in res.stderr
    assert "Traceback" not in res.stderr
    assert res.stdout == ""
