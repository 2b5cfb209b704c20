"""Tests for lzeebe.runtime.loader: the manifest checks, the two backends, the ODE for CVODES."""

import json
import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from _states import random_state

from lzeebe.manifest import GENERATED_DIR
from lzeebe.runtime.loader import FORMS, ModelError, load_model, ode_function
from lzeebe.runtime.scenario import load_scenario
from lzeebe.runtime.spacecraft import resolve

REPO = Path(__file__).resolve().parents[2]
CASE1 = REPO / "scenarios" / "case1.toml"
HAVE_CC = shutil.which("cc") is not None or shutil.which("gcc") is not None


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def pvec_by_form():
    """The Case 1 parameter vector, in the manifest's order (same for both forms)."""
    res = resolve(load_scenario(CASE1))
    return {
        form: res.vector(load_model(3, form, backend="serialized").parameters) for form in FORMS
    }


@pytest.fixture(scope="module")
def serialized():
    return {form: load_model(3, form, backend="serialized") for form in FORMS}


def copy_generated(tmp_path: Path) -> Path:
    """generated/booms3 copied to tmp_path/booms3; returns tmp_path (a generated_dir)."""
    shutil.copytree(GENERATED_DIR / "booms3", tmp_path / "booms3")
    return tmp_path


def edit_manifest(folder: Path, change) -> None:
    path = folder / "manifest.json"
    manifest = json.loads(path.read_text())
    change(manifest)
    path.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")


# --------------------------------------------------------------------------------------------
# Manifest checks
# --------------------------------------------------------------------------------------------


def test_untouched_copy_of_generated_folder_loads(tmp_path):
    # The control for the refusals below: a faithful copy is accepted.
    gen = copy_generated(tmp_path)
    model = load_model(3, "quaternion", backend="serialized", generated_dir=gen)
    assert model.folder == gen / "booms3"
    assert model.n_booms == 3
    assert model.nx == 19 and model.states[-4:] == ["e0", "e1", "e2", "e3"]
    assert load_model(3, "euler", backend="serialized", generated_dir=gen).nx == 18


def test_edited_casadi_file_is_refused_with_hash_mismatch(tmp_path):
    gen = copy_generated(tmp_path)
    target = gen / "booms3" / "quaternion_f.casadi"
    target.write_bytes(target.read_bytes() + b"\n")
    with pytest.raises(ModelError) as err:
        load_model(3, "quaternion", backend="serialized", generated_dir=gen)
    msg = str(err.value)
    assert "quaternion_f.casadi" in msg and "changed" in msg
    assert "lzeebe derive" in msg


def test_edited_c_source_is_refused_for_either_form(tmp_path):
    gen = copy_generated(tmp_path)
    src = gen / "booms3" / "lzeebe_booms3_core.c"
    src.write_text(src.read_text() + "/* edited */\n")
    with pytest.raises(ModelError, match=r"lzeebe_booms3_core\.c.*changed.*lzeebe derive"):
        load_model(3, "euler", backend="serialized", generated_dir=gen)


def test_missing_generated_file_is_refused(tmp_path):
    gen = copy_generated(tmp_path)
    (gen / "booms3" / "euler_jacobi.casadi").unlink()
    with pytest.raises(ModelError, match=r"euler_jacobi\.casadi is missing.*lzeebe derive"):
        load_model(3, "euler", backend="serialized", generated_dir=gen)


def test_manifest_of_another_casadi_minor_version_is_refused(tmp_path):
    gen = copy_generated(tmp_path)
    major, minor = ca.__version__.split(".")[:2]
    other = f"{major}.{int(minor) + 1}.0"

    def change(m):
        m["versions"]["casadi"] = other

    edit_manifest(gen / "booms3", change)  # manifest.json is not in its own files list
    with pytest.raises(ModelError) as err:
        load_model(3, "quaternion", backend="serialized", generated_dir=gen)
    msg = str(err.value)
    assert f"CasADi {other}" in msg and ca.__version__ in msg
    assert "lzeebe derive" in msg


def test_manifest_of_another_casadi_patch_version_is_accepted(tmp_path):
    gen = copy_generated(tmp_path)
    major, minor = ca.__version__.split(".")[:2]

    def change(m):
        m["versions"]["casadi"] = f"{major}.{minor}.987"

    edit_manifest(gen / "booms3", change)
    assert load_model(3, "quaternion", backend="serialized", generated_dir=gen).nx == 19


def test_manifest_for_another_boom_count_is_refused(tmp_path):
    gen = copy_generated(tmp_path)

    def change(m):
        m["model"]["n_booms"] = 4

    edit_manifest(gen / "booms3", change)
    with pytest.raises(ModelError, match=r"for 4 booms, not 3.*lzeebe derive"):
        load_model(3, "quaternion", backend="serialized", generated_dir=gen)


def test_missing_or_broken_manifest_is_refused(tmp_path):
    gen = copy_generated(tmp_path)
    manifest = gen / "booms3" / "manifest.json"
    manifest.write_text("{ not json")
    with pytest.raises(ModelError, match="lzeebe derive"):
        load_model(3, "quaternion", backend="serialized", generated_dir=gen)
    manifest.unlink()
    with pytest.raises(ModelError, match=r"missing.*lzeebe derive"):
        load_model(3, "quaternion", backend="serialized", generated_dir=gen)


@pytest.mark.parametrize("n", [5, 11])
def test_boom_count_without_generated_folder_is_refused(n):
    with pytest.raises(ModelError) as err:
        load_model(n, "quaternion")
    msg = str(err.value)
    assert f"{n} booms" in msg
    assert f"lzeebe derive --booms {n}" in msg
    assert "booms3" in msg  # says what generated/ does have


def test_empty_generated_dir_names_the_count(tmp_path):
    with pytest.raises(ModelError, match=r"3 booms.*none.*lzeebe derive --booms 3"):
        load_model(3, "quaternion", generated_dir=tmp_path)


def test_unknown_attitude_form_is_refused():
    with pytest.raises(ModelError, match="quaternion, euler"):
        load_model(3, "rodrigues")


def test_parameters_follow_the_manifest_order(serialized):
    manifest = json.loads((GENERATED_DIR / "booms3" / "manifest.json").read_text())
    names = [p["name"] for p in manifest["parameters"]]
    for form in FORMS:
        assert serialized[form].parameters == names
        assert serialized[form].states == manifest["forms"][form]["states"]
    assert serialized["quaternion"].backend == "serialized"


def test_keys_loads_only_the_functions_asked_for():
    model = load_model(3, "euler", backend="serialized", keys=["dcm", "jac_f_x"])
    assert sorted(model.functions) == ["dcm", "jac_f_x"]
    with pytest.raises(KeyError):
        model["f"]


# --------------------------------------------------------------------------------------------
# Backends and derivatives
# --------------------------------------------------------------------------------------------


def _rel(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler: the compiled backend is unavailable")
@pytest.mark.parametrize("form", FORMS)
def test_compiled_and_serialized_backends_agree(form, serialized, pvec_by_form):
    compiled = load_model(3, form, backend="compiled")
    assert compiled.backend == "compiled"
    ser = serialized[form]
    pvec = pvec_by_form[form]
    rng = np.random.default_rng(20240611)
    worst_f = worst_j = 0.0
    for k in range(20):
        x = random_state(form, rng)
        t = rng.uniform(0.0, 2e5)
        nu = float(k % 2)
        fc, fs = compiled.call("f", x, t, pvec, nu), ser.call("f", x, t, pvec, nu)
        jc, js = compiled.call("jac_f_x", x, t, pvec, nu), ser.call("jac_f_x", x, t, pvec, nu)
        assert fc.shape == (compiled.nx, 1) and jc.shape == (compiled.nx, compiled.nx)
        assert np.all(np.isfinite(fc)) and np.all(np.isfinite(jc))
        worst_f, worst_j = max(worst_f, _rel(fc, fs)), max(worst_j, _rel(jc, js))
    assert worst_f < 1e-12
    assert worst_j < 1e-12


@pytest.mark.parametrize("form", FORMS)
def test_jac_f_x_equals_central_differences_of_f(form, serialized, pvec_by_form):
    model, pvec = serialized[form], pvec_by_form[form]
    rng = np.random.default_rng(7)
    for k in range(3):
        x = random_state(form, rng)
        t, nu = rng.uniform(0.0, 2e5), float(k % 2)
        jac = model.call("jac_f_x", x, t, pvec, nu)
        fd = np.zeros_like(jac)
        for j in range(model.nx):
            h = 1e-5 * max(abs(x[j]), 1e-2)
            xp, xm = x.copy(), x.copy()
            xp[j] += h
            xm[j] -= h
            df = model.call("f", xp, t, pvec, nu) - model.call("f", xm, t, pvec, nu)
            fd[:, j] = df.ravel() / (2 * h)
        # column by column, relative to the column's size (the states have different units)
        for j in range(model.nx):
            scale = max(np.max(np.abs(jac[:, j])), 1e-300)
            assert np.max(np.abs(fd[:, j] - jac[:, j])) <= 1e-6 * scale, (form, j)
        assert np.count_nonzero(jac) > 2 * model.nx  # not trivially sparse


@pytest.mark.parametrize("form", FORMS)
def test_ode_function_jacobian_is_the_generated_one(form, serialized, pvec_by_form):
    model, pvec = serialized[form], pvec_by_form[form]
    ode = ode_function(model)
    custom = ode.jacobian()  # what CVODES asks for
    assert custom.name_out() == ["jac_xdot_x", "jac_xdot_t", "jac_xdot_p", "jac_xdot_nu"]
    x = ca.MX.sym("x", model.nx)
    t = ca.MX.sym("t")
    p = ca.MX.sym("p", len(pvec))
    nu = ca.MX.sym("nu")
    xdot = ode(x, t, p, nu)
    symbolic = ca.Function(
        "dode", [x, t, p, nu], [ca.jacobian(xdot, x), ca.jacobian(xdot, t), ca.jacobian(xdot, nu)]
    )
    rng = np.random.default_rng(3)
    for k in range(5):
        xv = random_state(form, rng)
        tv, nuv = rng.uniform(0.0, 2e5), float(k % 2)
        f0 = model.call("f", xv, tv, pvec, nuv)
        np.testing.assert_array_equal(np.array(ode(xv, tv, pvec, nuv)), f0)
        want = model.call("jac_f_x", xv, tv, pvec, nuv)
        jx, jt, jp, jn = (np.array(o) for o in custom(xv, tv, pvec, nuv, f0))
        sx, st, sn = (np.array(o) for o in symbolic(xv, tv, pvec, nuv))
        assert _rel(jx, want) < 1e-14 and _rel(sx, want) < 1e-14
        assert jp.shape == (model.nx, len(pvec)) and not np.any(jp)
        # ∂f/∂t and ∂f/∂ν against differences of f (f is linear in ν)
        h = 1.0
        fp, fm = model.call("f", xv, tv + h, pvec, nuv), model.call("f", xv, tv - h, pvec, nuv)
        ft = (fp - fm) / (2 * h)
        for got in (jt, st):
            assert np.max(np.abs(got - ft)) <= 1e-6 * np.max(np.abs(ft)) + 1e-18
        fnu = model.call("f", xv, tv, pvec, 1.0) - model.call("f", xv, tv, pvec, 0.0)
        assert np.max(np.abs(fnu)) > 0  # radiation does enter f
        for got in (jn, sn):
            assert np.max(np.abs(got - fnu)) <= 1e-9 * np.max(np.abs(fnu))
