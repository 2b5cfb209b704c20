"""The generated CasADi functions against the SymPy expressions they were made from."""

import casadi as ca
import numpy as np
import pytest
import sympy as sp

from lzeebe.derivation import frames
from lzeebe.derivation.codegen import Translator, build_functions, state_names


def random_point(d, form, rng):
    """Random state, time and parameters (O(1) scales, physical signs where it matters)."""
    s = d.symbols
    n = len(s.q)
    x = np.concatenate([rng.normal(size=n), rng.normal(scale=0.3, size=3), rng.normal(size=n)])
    att = rng.uniform(-1.2, 1.2, 3) if form == "euler" else rng.normal(size=4)
    x = np.concatenate([x, att])
    p = rng.uniform(0.5, 1.5, len(s.parameters))
    return x, float(rng.uniform(0, 100)), p, float(rng.uniform(0, 1))


def sympy_values(d, form, x, t, p, nu):
    """Numeric values for every symbol in X_dyn and A_dyn, computed with SymPy alone."""
    s = d.symbols
    n = len(s.q)
    vals = dict(zip(s.parameters, p, strict=True))
    vals.update(zip(s.p, x[:n], strict=True))
    vals.update(zip(s.omega, x[n : n + 3], strict=True))
    vals.update(zip(s.q, x[n + 3 : 2 * n + 3], strict=True))
    vals.update({s.t: t, s.nu: nu})
    att_syms = s.theta if form == "euler" else s.quat
    vals.update(zip(att_syms, x[2 * n + 3 :], strict=True))
    ell_expr = d["ell_euler"] if form == "euler" else frames.quaternion_dcm(s.quat)
    ell = ell_expr.xreplace(vals).evalf(30)
    vals.update(zip(list(s.dcm), list(ell), strict=True))
    sun = d["sun_body"].xreplace(vals).evalf(30)
    vals.update(zip(s.sun, list(sun), strict=True))
    return vals


def num(expr, vals):
    return np.array(sp.Matrix(expr).xreplace(vals).evalf(30), dtype=float)


@pytest.mark.parametrize("form", ["euler", "quaternion"])
def test_casadi_equals_sympy(d3, form):
    rng = np.random.default_rng(42)
    ff = build_functions(d3, form)
    s = d3.symbols
    n = len(s.q)
    for _ in range(3):
        x, t, p, nu = random_point(d3, form, rng)
        vals = sympy_values(d3, form, x, t, p, nu)
        a_dyn = num(d3["A_dyn"], vals)
        x_dyn = num(sp.Matrix.vstack(d3["Q_star"], d3["N_star"]), vals).ravel()
        a = np.array(ff.functions["A"](x, t, p))
        xx = np.array(ff.functions["X"](x, t, p, nu)).ravel()
        m = n + 3
        assert np.allclose(a[:m, :m], a_dyn, rtol=1e-12, atol=1e-12 * np.abs(a_dyn).max())
        scale = np.abs(x_dyn).max()
        assert np.allclose(xx[:m], x_dyn, rtol=1e-12, atol=1e-12 * scale)
        # f = [A]^-1 {X} (dynamic block), by a dense solve against the Schur-complement code
        f = np.array(ff.functions["f"](x, t, p, nu)).ravel()
        assert np.allclose(f[:m], np.linalg.solve(a_dyn, x_dyn), rtol=1e-10, atol=1e-12 * scale)
        h_sym = float(sp.sympify(d3["h"]).xreplace(vals).evalf(30))
        h = float(ff.functions["jacobi"](x, t, p))
        assert h == pytest.approx(h_sym, rel=1e-12)


@pytest.mark.parametrize("form", ["euler", "quaternion"])
def test_jacobians_equal_central_differences(d3, form):
    rng = np.random.default_rng(3)
    ff = build_functions(d3, form)
    x, t, p, nu = random_point(d3, form, rng)
    for fname, jname in (("f", "jac_f_x"), ("X", "jac_X_x")):
        fn, jac = ff.functions[fname], np.array(ff.functions[jname](x, t, p, nu))
        fd = np.zeros_like(jac)
        for k in range(len(x)):
            h = 1e-6 * max(1.0, abs(x[k]))
            xp, xm = x.copy(), x.copy()
            xp[k] += h
            xm[k] -= h
            fd[:, k] = (np.array(fn(xp, t, p, nu)) - np.array(fn(xm, t, p, nu))).ravel() / (2 * h)
        assert np.allclose(jac, fd, rtol=1e-6, atol=1e-6 * np.abs(jac).max())


def test_euler_and_quaternion_forms_agree(d3):
    """Same physical state in both forms: same ṗ, ω̇, q̇, and consistent attitude rates."""
    rng = np.random.default_rng(5)
    fe, fq = build_functions(d3, "euler"), build_functions(d3, "quaternion")
    n = len(d3.symbols.q)
    x, t, p, nu = random_point(d3, "euler", rng)
    ell = np.array(fe.functions["dcm"](x))
    from lzeebe.runtime.attitude import quaternion_from_dcm

    e = quaternion_from_dcm(ell)
    xq = np.concatenate([x[: 2 * n + 3], e])
    assert np.allclose(np.array(fq.functions["dcm"](xq)), ell, atol=1e-13)
    dfe = np.array(fe.functions["f"](x, t, p, nu)).ravel()
    dfq = np.array(fq.functions["f"](xq, t, p, nu)).ravel()
    assert np.allclose(dfe[: 2 * n + 3], dfq[: 2 * n + 3], rtol=1e-12, atol=1e-12)
    # the DCM rate from each form's attitude rates agrees
    h = 1e-7
    le = np.array(fe.functions["dcm"](np.concatenate([x[:-3], x[-3:] + h * dfe[-3:]])))
    lq = np.array(fq.functions["dcm"](np.concatenate([xq[:-4], e + h * dfq[-4:]])))
    assert np.allclose((le - ell) / h, (lq - ell) / h, atol=1e-5)


def test_translator_handles_every_node_and_refuses_unknowns():
    a, b = sp.symbols("a b", real=True)
    xa, xb = ca.SX.sym("a"), ca.SX.sym("b")
    tr = Translator({a: xa, b: xb})
    exprs = [
        sp.sin(a) * sp.cos(b) ** 3,
        sp.sqrt(a) / b**2,
        a ** sp.Rational(3, 2),
        sp.tan(a) + sp.pi,
    ]
    out = tr.translate(exprs)
    fn = ca.Function("t", [xa, xb], out)
    vals = fn(0.7, 1.3)
    for e, v in zip(exprs, vals, strict=True):
        assert float(v) == pytest.approx(float(e.subs({a: 0.7, b: 1.3})), rel=1e-14)
    with pytest.raises(KeyError):
        Translator({a: xa}).translate([a + sp.Symbol("c")])
    with pytest.raises(TypeError):
        Translator({a: xa}).translate([sp.exp(a)])


def test_save_load_round_trip(d3, tmp_path):
    ff = build_functions(d3, "quaternion")
    rng = np.random.default_rng(9)
    x, t, p, nu = random_point(d3, "quaternion", rng)
    f = ff.functions["f"]
    f.save(str(tmp_path / "f.casadi"))
    g = ca.Function.load(str(tmp_path / "f.casadi"))
    assert g.name_in() == ["x", "t", "p", "nu"] and g.name_out() == ["xdot"]
    assert np.array_equal(np.array(f(x, t, p, nu)), np.array(g(x, t, p, nu)))


def test_state_order_is_eq58(d3):
    names = state_names(d3.model, "euler")
    assert names[:6] == [f"p{k}" for k in range(1, 7)]
    assert names[6:9] == ["wx", "wy", "wz"]
    assert names[9:15] == [f"q{k}" for k in range(1, 7)]
    assert names[15:] == ["theta1", "theta2", "theta3"]
