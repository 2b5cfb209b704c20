"""Booms in the spacecraft plane: the general geometry reduces to the report's planar model.

``data/planar_reference.npz`` holds the outputs of the generated f, h, tips, [J] and {K} of the
planar model as it was generated before booms could leave the plane (main at the commit stored
in the file), at random states, times and parameters with random boom azimuths β_i (twelve per
model and form). The model generated now, which has each boom's elevation γ_i as a parameter,
must give the same numbers at γ_i = 0, to 1e-13 of each output's size.
"""

from pathlib import Path

import numpy as np
import pytest

import lzeebe

REFERENCE = Path(__file__).parent / "data" / "planar_reference.npz"
KEYS = ("f", "jacobi", "tips", "inertia", "momentum")


@pytest.fixture(scope="module")
def reference():
    with np.load(REFERENCE) as data:
        return {k: data[k] for k in data.files}


@pytest.mark.parametrize("form", ["euler", "quaternion"])
@pytest.mark.parametrize("n_booms", [3, 4])
def test_generated_functions_at_zero_elevation_equal_the_planar_model(reference, n_booms, form):
    pre = f"booms{n_booms}_{form}_"
    old_names = [str(n) for n in reference[pre + "parameters"]]
    model = lzeebe.load_model(n_booms, form)
    names = model.parameters
    assert set(names) - set(old_names) == {f"gamma{i}" for i in range(1, n_booms + 1)}
    checked = 0
    for k in range(len(reference[pre + "t"])):
        old_p = dict(zip(old_names, reference[pre + "p"][k], strict=True))
        p = np.array([old_p.get(nm, 0.0) for nm in names])  # γ_i = 0
        args = {"x": reference[pre + "x"][k], "t": reference[pre + "t"][k], "p": p, "nu": 1.0}
        for key in KEYS:
            fn = model[key]
            out = fn(*[args[a] for a in fn.name_in()])
            out = np.array(out[0] if isinstance(out, list | tuple) else out).ravel()
            old = reference[pre + key][k]
            scale = np.max(np.abs(old))
            assert scale > 0
            err = np.max(np.abs(out - old)) / scale
            assert err < 1e-13, (key, k, err)
            checked += 1
    assert checked == len(KEYS) * 12


def test_the_reference_comes_from_the_planar_model(reference):
    """The file is what its docstring says: the pre-change parameter order, with no γ_i."""
    for n in (3, 4):
        names = [str(x) for x in reference[f"booms{n}_euler_parameters"]]
        assert not any(nm.startswith("gamma") for nm in names)
        assert [nm for nm in names if nm.startswith("beta")] == [
            f"beta{i}" for i in range(1, n + 1)
        ]
    assert len(str(reference["commit"])) == 40
