"""The shipped four-boom designs: the report's tetrahedron and the in-plane square."""

import math

import numpy as np
import pytest

import lzeebe


def booms_inertia(name: str) -> tuple[np.ndarray, lzeebe.Spacecraft]:
    """The undeformed booms' [J] (the generated inertia at q = 0 minus the hub's), kg m²."""
    sc = lzeebe.load_scenario(name)
    craft = lzeebe.Spacecraft.from_scenario(sc)
    model = lzeebe.load_model(sc.n_booms, "euler", keys=["inertia"])
    x = np.zeros(model.nx)
    total = np.array(model.call("inertia", x, craft.parameter_vector(model.parameters)))
    h = sc.hub.inertia_kg_m2
    hub = np.array([[h.xx, -h.xy, -h.xz], [-h.xy, h.yy, -h.yz], [-h.xz, -h.yz, h.zz]])
    return total - hub, craft


def boom_axes(name: str) -> np.ndarray:
    sc = lzeebe.load_scenario(name)
    b = np.radians([bm.angle_deg for bm in sc.booms])
    g = np.radians([bm.elevation_deg for bm in sc.booms])
    return np.stack([np.cos(g) * np.cos(b), np.cos(g) * np.sin(b), np.sin(g)], axis=1)


def test_the_tetrahedral_balloons_are_at_the_corners_of_a_regular_tetrahedron():
    e = boom_axes("tetrahedral")
    cosines = (e @ e.T)[np.triu_indices(4, 1)]
    np.testing.assert_allclose(cosines, -1 / 3, atol=1e-15)
    np.testing.assert_allclose(e.sum(axis=0), 0.0, atol=1e-15)  # the balloons' centroid is C


def test_the_tetrahedral_booms_inertia_is_isotropic():
    """Σ_i J_i(1 − e_i e_iᵀ) with Σ e_i e_iᵀ = (4/3)·1 for a regular tetrahedron: (8/3) J · 1."""
    booms, craft = booms_inertia("tetrahedral")
    j = craft.modes[0].J
    np.testing.assert_allclose(booms, 8 / 3 * j * np.eye(3), rtol=1e-13, atol=1e-12 * j)
    moments = np.linalg.eigvalsh(booms)
    assert (moments.max() - moments.min()) / moments.max() < 1e-13


def test_the_square_booms_inertia_has_the_three_booms_shape():
    """Four booms in the plane give (I, I, 2I), as three do: the same planar equilibrium."""
    square, craft = booms_inertia("square")
    j = craft.modes[0].J
    np.testing.assert_allclose(square, np.diag([2 * j, 2 * j, 4 * j]), rtol=1e-13, atol=1e-9)
    three, craft3 = booms_inertia("case1")
    j3 = craft3.modes[0].J
    np.testing.assert_allclose(three, np.diag([1.5 * j3, 1.5 * j3, 3 * j3]), rtol=1e-13, atol=1e-9)


@pytest.mark.parametrize("elevation", [-19.47122063449069, 35.0, 90.0])
def test_a_raised_boom_moves_its_tip_out_of_the_plane(elevation):
    """The generated tip position of an undeformed boom is ℓ e with the scenario's γ."""
    sc = lzeebe.load_scenario("case1", [f"booms[2].elevation_deg={elevation}"])
    craft = lzeebe.Spacecraft.from_scenario(sc)
    model = lzeebe.load_model(3, "euler", keys=["tips"])
    tips = np.array(
        model.call("tips", np.zeros(model.nx), craft.parameter_vector(model.parameters))[0]
    )
    g, b = math.radians(elevation), math.radians(120.0)
    ell = sc.booms[1].root_radius_m + sc.booms[1].length_m
    expected = ell * np.array([math.cos(g) * math.cos(b), math.cos(g) * math.sin(b), math.sin(g)])
    np.testing.assert_allclose(tips[:, 1], expected, atol=1e-12)
    np.testing.assert_allclose(tips[:, 0], [ell, 0.0, 0.0], atol=1e-12)
