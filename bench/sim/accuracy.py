"""Accuracy: common coordinates, errors against the reference, the (error, time) front."""

from __future__ import annotations

import math

import numpy as np

import lzeebe

from .point import Point

GROUPS = ("p", "ω", "q", "ℓ")


def common(x: np.ndarray, model) -> dict:
    """(p, ω, q, [ℓ]) at the output instants, whatever the attitude coordinates."""
    nq = 2 * model.n_booms
    rows = len(x)
    ell = np.array(model["dcm"].map(rows)(x.T)).T.reshape(rows, 3, 3).transpose(0, 2, 1)
    return {
        "p": x[:, :nq],
        "ω": x[:, nq : nq + 3],
        "q": x[:, nq + 3 : 2 * nq + 3],
        "ℓ": ell.reshape(rows, 9),
    }


def abs_theta1(c: dict) -> np.ndarray:
    """|θ1| [rad] at each output instant of the common coordinates `c`."""
    return np.abs(lzeebe.euler_from_dcm(c["ℓ"].reshape(-1, 3, 3))[:, 0])


def errors(a: dict, ref: dict) -> tuple[dict, int]:
    """Per group: max over instants and components of |a − ref| / max|ref|; the worst instant."""
    n = min(len(a["p"]), len(ref["p"]))
    per = {
        g: np.max(np.abs(a[g][:n] - ref[g][:n]), axis=1) / np.max(np.abs(ref[g])) for g in GROUPS
    }
    worst = np.max(np.stack(list(per.values())), axis=0)
    return {g: float(np.max(v)) for g, v in per.items()}, int(np.argmax(worst))


def set_errors(points: list[Point], models: dict, ref_c: dict, t_out, period: float) -> None:
    """Fill in each point's errors against the reference and where (in orbits) it is worst."""
    for p in points:
        p.err, k = errors(common(p.x, models[p.form]), ref_c)
        p.t_worst = t_out[k] / period


def pareto_front(points: list[Point]) -> list[Point]:
    """The finished points that no other is both as accurate and faster than, by error."""
    pts = [p for p in points if p.finished and p.err_max > 0]
    return sorted(
        (p for p in pts if not any(o.err_max <= p.err_max and o.wall < p.wall for o in pts)),
        key=lambda p: p.err_max,
    )


def front_time(points: list[Point], err: float) -> tuple[float | None, str]:
    """The time the route of `points` needs for error `err`, log-log on its Pareto front; and a
    note: "≥" if its loosest point is already as accurate, or why there is no time."""
    front = pareto_front(points)
    if not front or err < front[0].err_max:
        return None, "beyond the runtime sweep"
    if err >= front[-1].err_max:
        return front[-1].wall, "≥"  # the runtime's loosest point is already as accurate
    for lo, hi in zip(front[:-1], front[1:], strict=True):
        if lo.err_max <= err <= hi.err_max:
            w = math.log(err / lo.err_max) / math.log(hi.err_max / lo.err_max)
            return math.exp((1 - w) * math.log(lo.wall) + w * math.log(hi.wall)), ""
    return None, "?"


def smallest_ratio(lam: list[Point], rt_points: list[Point], unc: float):
    """(ratio, note, error) of the lambdify point with the smallest time ratio to the runtime at
    equal accuracy, counting only errors above the reference's uncertainty; None if none."""
    verdicts = []
    for p in lam:
        t_rt, note = front_time(rt_points, p.err_max)
        if t_rt is not None and not p.err_max < unc:
            verdicts.append((p.wall / t_rt, note, p.err_max))
    return min(verdicts) if verdicts else None
