"""The state vector's layout by name (lzeebe.runtime.layout.StateLayout) against the state names
the derivation wrote into each manifest (Eq. 58), for both attitude forms and 3 and 4 booms."""

import dataclasses

import numpy as np
import pytest

import lzeebe
from lzeebe.manifest import GENERATED_DIR, Manifest
from lzeebe.runtime.layout import StateLayout

FORMS = ("quaternion", "euler")
ATTITUDE = {"euler": ["theta1", "theta2", "theta3"], "quaternion": ["e0", "e1", "e2", "e3"]}
CASES = [(n, form) for n in (3, 4) for form in FORMS]


def manifest_states(n_booms: int, form: str) -> list[str]:
    return list(Manifest.read(GENERATED_DIR / f"booms{n_booms}").forms[form].states)


@pytest.mark.parametrize("n_booms, form", CASES)
def test_slices_pick_the_manifests_state_names(n_booms, form):
    states = manifest_states(n_booms, form)
    lay = StateLayout.from_states(states)
    assert (lay.n_booms, lay.form) == (n_booms, form)
    assert lay.n_q == 2 * n_booms
    assert lay.nx == len(states) == 4 * n_booms + 3 + len(ATTITUDE[form])
    assert lay.names == tuple(states)
    nq = 2 * n_booms
    assert states[lay.p] == [f"p{k}" for k in range(1, nq + 1)]
    assert states[lay.omega] == ["wx", "wy", "wz"]
    assert states[lay.q] == [f"q{k}" for k in range(1, nq + 1)]
    assert states[lay.attitude] == ATTITUDE[form]
    # the four slices partition the state vector, in this order
    covered = [i for s in (lay.p, lay.omega, lay.q, lay.attitude) for i in range(lay.nx)[s]]
    assert covered == list(range(lay.nx))


@pytest.mark.parametrize("n_booms, form", CASES)
def test_the_models_layout_is_its_manifests(n_booms, form):
    model = lzeebe.load_model(n_booms, form, backend="serialized", keys=["dcm"])
    assert model.layout == StateLayout.from_states(manifest_states(n_booms, form))
    assert model.layout == StateLayout(n_booms, form)
    assert model.layout.nx == model.nx and model.states == manifest_states(n_booms, form)


@pytest.mark.parametrize("n_booms, form", CASES)
def test_assemble_and_slices_on_stacked_states(n_booms, form):
    lay = StateLayout(n_booms, form)
    rng = np.random.default_rng(n_booms)
    p, w, q = rng.normal(size=lay.n_q), rng.normal(size=3), rng.normal(size=lay.n_q)
    att = rng.normal(size=len(ATTITUDE[form]))
    x = lay.assemble(p, w, q, att)
    assert x.shape == (lay.nx,) and x.dtype == float
    for part, s in ((p, lay.p), (w, lay.omega), (q, lay.q), (att, lay.attitude)):
        np.testing.assert_array_equal(x[s], part)
    xs = np.stack([x, 2 * x, 3 * x])  # (n, nx): the slices work on the last axis
    np.testing.assert_array_equal(xs[..., lay.q], np.outer([1, 2, 3], q))
    with pytest.raises(ValueError, match=f"expected {lay.nx}"):
        lay.assemble(p, w, q, att[:-1])


def _swapped(states, i, j):
    out = list(states)
    out[i], out[j] = out[j], out[i]
    return out


@pytest.mark.parametrize("n_booms, form", CASES)
def test_from_states_refuses_a_wrong_order(n_booms, form):
    states = manifest_states(n_booms, form)
    nq = 2 * n_booms
    p, w, q, att = (
        states[:nq],
        states[nq : nq + 3],
        states[nq + 3 : 2 * nq + 3],
        states[2 * nq + 3 :],
    )
    assert p + w + q + att == states and att == ATTITUDE[form]
    other = ATTITUDE["euler" if form == "quaternion" else "quaternion"]
    wrong = {
        "p1 and p2 swapped": _swapped(states, 0, 1),
        "wx and wz swapped": _swapped(states, nq, nq + 2),
        "q before p": q + w + p + att,
        "omega last": p + q + att + w,
        "attitude first": att + p + w + q,
        "attitude reversed": p + w + q + att[::-1],
        "reversed": states[::-1],
        "one missing": states[:-1],
        "one extra": [*states, "extra"],
        "a q dropped": p + w + q[1:] + att,
        "mixed attitude": p + w + q + ["e0", *ATTITUDE["euler"][1:]],
        "renamed": [s.upper() for s in states],
    }
    for what, names in wrong.items():
        assert names != states, what
        with pytest.raises(ValueError, match="not in the order of Eq"):
            StateLayout.from_states(names)
    # the controls: a tuple of the right names; the other form's attitude is the other form
    assert StateLayout.from_states(tuple(states)) == StateLayout(n_booms, form)
    assert StateLayout.from_states(p + w + q + other).form != form


def test_layout_is_frozen_and_knows_its_forms():
    lay = StateLayout(3, "euler")
    with pytest.raises(dataclasses.FrozenInstanceError):
        lay.n_booms = 4
    with pytest.raises(ValueError, match="rodrigues"):
        StateLayout(3, "rodrigues")
    assert StateLayout(3, "euler") == StateLayout.from_states(StateLayout(3, "euler").names)
    assert StateLayout(3, "euler") != StateLayout(3, "quaternion")
