"""Tests for lzeebe.runtime.cfunc: the generated C called through ctypes agrees with CasADi's call
of the same function, and RK4-Gill (``lzeebe.RK4Gill``, which takes ``Model.evaluator("f")``)
gives the same trajectory through either path."""

import dataclasses
import shutil
import subprocess
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from _states import random_state

import lzeebe
from lzeebe.runtime import cfunc
from lzeebe.runtime.cfunc import CFunction, compiled_function, library_path
from lzeebe.runtime.loader import FORMS, load_model

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"
CC = shutil.which("cc") or shutil.which("gcc")
needs_cc = pytest.mark.skipif(CC is None, reason="no C compiler: the compiled backend is absent")

# dense-output functions, and the sparse ∂f/∂x and [A] (scattered into a dense matrix)
KEYS = ("f", "jac_f_x", "jac_f_tnu", "dcm", "jacobi", "tips", "momentum", "A", "X")


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def compiled():
    if CC is None:
        pytest.skip("no C compiler")
    return {form: load_model(3, form, backend="compiled") for form in FORMS}


@pytest.fixture(scope="module")
def pvec():
    craft = lzeebe.Spacecraft.from_scenario(lzeebe.load_scenario(SCENARIOS / "case1.toml"))
    model = load_model(3, "quaternion", backend="serialized", keys=["f"])
    return craft.parameter_vector(model.parameters)


def inputs_for(model, key, x, t, p, nu):
    by_name = {"x": x, "t": t, "p": p, "nu": nu}
    entry = model.manifest.forms[model.form].functions[key]
    return [by_name[name] for name in entry.inputs]


def rel(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), np.finfo(float).tiny))


def casadi_first_output(model, key, args) -> np.ndarray:
    out = model[key](*args)
    out = out[0] if isinstance(out, (list, tuple)) else out
    return np.array(out)


# --------------------------------------------------------------------------------------------
# CFunction against CasADi's call
# --------------------------------------------------------------------------------------------


@needs_cc
@pytest.mark.parametrize("form", FORMS)
def test_cfunction_equals_the_casadi_call_at_random_states(form, compiled, pvec):
    model = compiled[form]
    funcs = {key: compiled_function(model, key) for key in KEYS}
    assert all(isinstance(c, CFunction) for c in funcs.values())
    rng = np.random.default_rng(20240612)
    worst = dict.fromkeys(KEYS, 0.0)
    for k in range(20):
        x, t, nu = random_state(form, rng), float(rng.uniform(0.0, 2e5)), float(k % 2)
        for key, c in funcs.items():
            args = inputs_for(model, key, x, t, pvec, nu)
            want = casadi_first_output(model, key, args)
            got = c(*args)
            assert got.shape == ((want.shape[0],) if want.shape[1] == 1 else want.shape)
            assert np.all(np.isfinite(got))
            worst[key] = max(worst[key], rel(got.reshape(want.shape), want))
    assert max(worst.values()) <= 1e-14, worst


@needs_cc
def test_cfunction_shapes_sparsity_and_new_arrays(compiled, pvec):
    model = compiled["quaternion"]
    f, jac = compiled_function(model, "f"), compiled_function(model, "jac_f_x")
    assert (
        f.n_in == 4
        and f.n_out == 1
        and f.size_in == [19, 1, len(model.parameters), 1]
        and f.shape_out == (19,)
    )
    assert jac.shape_out == (19, 19)
    nrow, ncol, pattern = jac.sparsity_out[0]
    sp = model["jac_f_x"].sparsity_out(0)
    assert (nrow, ncol) == (sp.size1(), sp.size2()) and pattern is not None
    np.testing.assert_array_equal(pattern[0], sp.colind())
    np.testing.assert_array_equal(pattern[1], sp.row())
    x = random_state("quaternion", np.random.default_rng(1))
    a, b = f(x, 10.0, pvec, 1.0), f(x, 10.0, pvec, 1.0)
    assert a is not b and not np.shares_memory(a, b)
    a[:] = 0.0  # the caller owns what it got
    np.testing.assert_array_equal(b, f(x, 10.0, pvec, 1.0))
    # inputs as lists, 1-element arrays and NumPy scalars; out= is filled and returned
    out = np.empty(19)
    assert f(list(x), np.array([10.0]), pvec, np.float64(1.0), out=out) is out
    np.testing.assert_array_equal(out, b)
    jo = np.full((19, 19), np.nan)
    jac(x, 10.0, pvec, 1.0, out=jo)
    np.testing.assert_array_equal(jo, jac(x, 10.0, pvec, 1.0))  # structural zeros written too
    with pytest.raises(ValueError, match="19 elements was given 18"):
        f(x[:-1], 10.0, pvec, 1.0)
    with pytest.raises(ValueError, match="out= is float64 \\(18,\\)"):
        f(x, 10.0, pvec, 1.0, out=np.empty(18))
    with pytest.raises(TypeError, match="takes 4 inputs"):
        f(x, 10.0, pvec)


@needs_cc
def test_dense_matrix_output_is_column_major_like_casadi(compiled):
    model = compiled["euler"]
    x = random_state("euler", np.random.default_rng(3))
    got = compiled_function(model, "dcm")(x)
    np.testing.assert_array_equal(got, np.array(model["dcm"](x)))
    assert not np.allclose(got, got.T)  # a transpose would have been seen


@needs_cc
def test_sparse_inputs_are_refused_and_general_patterns_are_read(tmp_path):
    """A small function generated here: a sparse input is refused, a dense matrix input is read
    column-major, a sparse output is scattered, a function without n_in/n_out still binds."""
    a = ca.SX.sym("a", 2)
    m = ca.SX.sym("m", 2, 3)
    s = ca.SX.sym("s", ca.Sparsity.lower(3))
    g = ca.Function("g", [a, m], [ca.vertcat(a[0] * m[0, 1], ca.SX(1, 1), m[1, 2] + a[1]), m @ m.T])
    h = ca.Function("h", [s], [ca.sum1(ca.sum2(s))])
    src = tmp_path / "small.c"
    gen = ca.CodeGenerator("small.c")
    gen.add(g)
    gen.add(h)
    gen.generate(str(tmp_path) + "/")
    so = tmp_path / "small.so"
    subprocess.run([CC, "-O2", "-shared", "-fPIC", str(src), "-o", str(so), "-lm"], check=True)

    cg = CFunction(so, "g")
    av, mv = np.array([2.0, -3.0]), np.arange(6.0).reshape(2, 3) + 1.0
    got = cg(av, mv)
    want = np.array(g(av, mv)[0]).ravel()
    assert cg.sparsity_out[0][2] is not None  # the structural zero of output 0
    np.testing.assert_array_equal(got, want)
    with pytest.raises(ValueError, match="input 0 is sparse"):
        CFunction(so, "h")
    with pytest.raises(AttributeError, match="no CasADi function 'nope'"):
        CFunction(so, "nope")

    # the same library with n_in/n_out and checkout/release/incref/decref stripped
    text = src.read_text()
    for sym in ("g_n_in", "g_n_out", "g_checkout", "g_release", "g_incref", "g_decref"):
        text = text.replace(f"CASADI_SYMBOL_EXPORT casadi_int {sym}(", f"static casadi_int {sym}(")
        text = text.replace(f"CASADI_SYMBOL_EXPORT int {sym}(", f"static int {sym}(")
        text = text.replace(f"CASADI_SYMBOL_EXPORT void {sym}(", f"static void {sym}(")
    bare = tmp_path / "bare.c"
    bare.write_text(text)
    so2 = tmp_path / "bare.so"
    subprocess.run([CC, "-O2", "-shared", "-fPIC", str(bare), "-o", str(so2), "-lm"], check=True)
    cb = CFunction(so2, "g")
    assert (cb.n_in, cb.n_out, cb.mem) == (2, 2, 0)
    np.testing.assert_array_equal(cb(av, mv), want)


# --------------------------------------------------------------------------------------------
# compiled_function
# --------------------------------------------------------------------------------------------


def test_compiled_function_is_none_for_a_serialized_model():
    for form in FORMS:
        model = load_model(3, form, backend="serialized", keys=["f"])
        assert model.backend == "serialized"
        assert compiled_function(model, "f") is None


@needs_cc
def test_compiled_function_finds_the_library_load_model_made(compiled, tmp_path, monkeypatch):
    model = compiled["quaternion"]
    so = library_path(model, "f")
    assert so.is_file() and so.name == "lzeebe_booms3_core.so"
    assert library_path(model, "A").name == "lzeebe_booms3_extra.so"
    assert compiled_function(model, "f").so_path == so
    with pytest.raises(KeyError):
        compiled_function(model, "no_such_function")
    # the model keeps the libraries load_model made: a later $LZEEBE_CACHE does not move them
    monkeypatch.setenv("LZEEBE_CACHE", str(tmp_path / "empty-cache"))
    assert library_path(model, "f") == so and compiled_function(model, "f").so_path == so

    def with_core(path):
        return dataclasses.replace(model, libraries={**model.libraries, "core": path})

    assert compiled_function(with_core(tmp_path / "gone.so"), "f") is None  # cannot be found
    not_a_library = tmp_path / "not_a_library.so"
    not_a_library.write_bytes(b"not ELF")
    assert compiled_function(with_core(not_a_library), "f") is None  # cannot be loaded
    other = library_path(model, "A")  # a CasADi library, but not the one that holds f
    assert compiled_function(with_core(other), "f") is None
    assert isinstance(compiled_function(with_core(so), "f"), CFunction)


# --------------------------------------------------------------------------------------------
# RK4-Gill through the C call
# --------------------------------------------------------------------------------------------


def rk4_run(monkeypatch, spy=True):
    """(Integration, summary, evaluators made) of a short RK4-Gill run in memory; records
    whether the C call was used."""
    used = {}
    real_cf = cfunc.compiled_function

    def spy_cf(model, key):
        used[key] = real_cf(model, key)
        return used[key]

    with monkeypatch.context() as m:
        if spy:
            m.setattr(cfunc, "compiled_function", spy_cf)
        scenario = lzeebe.load_scenario(
            SCENARIOS / "case2b.toml",
            ["run.orbits=0.05", "run.rk4_step_s=1", 'run.integrator="rk4-gill"'],
        )
        run = lzeebe.simulate(scenario)
    assert run.summary["integrator"] == "rk4-gill"
    return run.integration, run.summary, used


@needs_cc
def test_rk4_gill_trajectory_is_the_same_through_the_c_call(monkeypatch):
    fast, s_fast, used = rk4_run(monkeypatch)
    assert s_fast["backend"] == "compiled" and isinstance(used["f"], CFunction)
    monkeypatch.setattr(cfunc, "compiled_function", lambda model, key: None)
    slow, s_slow, _ = rk4_run(monkeypatch, spy=False)
    assert fast.finished and slow.finished
    assert (fast.steps, fast.rhs_evaluations) == (slow.steps, slow.rhs_evaluations)
    np.testing.assert_array_equal(fast.t, slow.t)
    np.testing.assert_array_equal(fast.nu, slow.nu)
    assert fast.x.shape == slow.x.shape and fast.x.shape[0] > 10
    assert rel(fast.x, slow.x) <= 1e-12
    # column by column too, so that a small state block is not hidden by a large one
    for j in range(fast.x.shape[1]):
        scale = np.max(np.abs(slow.x[:, j]))
        assert np.max(np.abs(fast.x[:, j] - slow.x[:, j])) <= 1e-12 * scale
    print(
        f"RK4-Gill integration wall: C via ctypes {s_fast['integration_wall_s']:.3f} s, "
        f"CasADi call {s_slow['integration_wall_s']:.3f} s"
    )
