"""Random states shared by the runtime tests (not a test module)."""

import numpy as np


def random_state(form: str, rng: np.random.Generator) -> np.ndarray:
    """A state of moderate size: rates of a slow tumble, deflections of tens of centimetres,
    |θ1| below 80° for the Euler form, a unit quaternion otherwise (3 booms)."""
    p = rng.normal(0.0, 1e-2, 6)
    omega = rng.normal(0.0, 1e-2, 3)
    q = rng.normal(0.0, 0.2, 6)
    if form == "quaternion":
        e = rng.normal(size=4)
        att = e / np.linalg.norm(e)
    else:
        lim = np.radians(80)
        att = np.array(
            [rng.uniform(-lim, lim), rng.uniform(-np.pi, np.pi), rng.uniform(-np.pi, np.pi)]
        )
    return np.concatenate([p, omega, q, att])
