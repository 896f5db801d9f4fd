"""Discrete-versus-continuous cases: the lattice Laplacian next to one wall against the integral.

Not in the paper. The paper's continuous analysis (Figures 4-7) is an integral;
the solver sums over a lattice. These cases put the two side by side at one
fixed h: for each field, wall model, kernel and dx/h, the discrete Laplacian of
``u = (f(y), 0)`` on the unsheared channel lattice
(``sphverify.solver.discrete.discrete_laplacian``), averaged along each lattice
row, next to the continuous ``sphverify.laplacian`` at the same heights.

Conventions: wall at y = 0 (velocity 0), fluid at y > 0, channel B = 1, L = 2,
MVT, h = :data:`GAP_H`; rows with ``y <= GAP_Q_MAX h`` only, which the top wall
(at y = B) cannot reach for either kernel (gaussian3: support 3h; gaussian:
interaction radius 6h). On the unsheared lattice every particle of a row has
the same value; the case stores the spread along the row to show it.
"""
from __future__ import annotations

import numpy as np

from .._validate import choice
from ..fields import FIELDS
from ..operators import laplacian
from ..solver.discrete import discrete_laplacian
from .cases import FIELDS_STUDIED, WALLS_STUDIED, Case, CaseKind, q_grid, register_kind

__all__ = ["gap_case", "gap_cases", "gap_settings", "GAP_H", "GAP_Q_MAX"]

#: The fixed smoothing length of the gap study (B = 1).
GAP_H = 0.1
#: Rows kept: y <= GAP_Q_MAX * h (the wall layer of gaussian3 and one h beyond).
GAP_Q_MAX = 4.0
#: Points of the continuous reference line on 0 <= y/h <= GAP_Q_MAX.
_LINE_POINTS = 81
#: dx/h and kernels per level (the same at both: the study is cheap, a few seconds).
_SETTINGS = {
    "quick": {"dx_over_h": (0.5, 0.25, 0.125), "kernels": ("gaussian3", "gaussian")},
    "full": {"dx_over_h": (0.5, 0.25, 0.125), "kernels": ("gaussian3", "gaussian")},
}


def gap_settings(level: str) -> dict:
    """dx/h values and kernels of the gap study.

    Parameters
    ----------
    level : {"quick", "full"}
        The report's level.

    Returns
    -------
    dict
        ``"dx_over_h"``: tuple of dx/h; ``"kernels"``: tuple of kernel ids.
    """
    return _SETTINGS[choice("level", level, _SETTINGS)]


def _gap(p: dict) -> dict:
    """Row means of the discrete Laplacian, the continuous one at the rows and on a fine line."""
    h = p["h"]
    y, values = discrete_laplacian(p["field"], p["wall"], p["operator"], p["kernel"], h,
                                   p["dx_over_h"])
    near = y <= p["q_max"] * h * (1 + 1e-12)
    y, values = y[near], values[near]
    line_q = q_grid(0.0, p["q_max"], _LINE_POINTS, "lin")
    field = FIELDS.resolve(p["field"])
    cont = laplacian(p["field"], p["wall"], p["operator"], p["kernel"], h, y)
    line = laplacian(p["field"], p["wall"], p["operator"], p["kernel"], h, line_q * h)
    return {"q": (y / h).tolist(), "y": y.tolist(), "discrete": values.mean(axis=1).tolist(),
            "row_spread": float(np.max(np.ptp(values, axis=1))), "continuous": cont.tolist(),
            "exact": np.broadcast_to(field.laplacian(y), y.shape).tolist(),
            "line_q": line_q.tolist(), "line_continuous": line.tolist()}


register_kind(CaseKind("discrete-gap", _gap))


def gap_case(field, wall, kernel, dx_over_h, *, h=GAP_H, operator="mvt") -> Case:
    """A ``discrete-gap`` case (floats rounded to 15 digits, as every case).

    Parameters
    ----------
    field, wall, kernel : str
        Ids of the manufactured field, the wall model and the kernel.
    dx_over_h : float
        Lattice spacing over smoothing length.
    h : float, optional
        Smoothing length (B = 1).
    operator : str, optional
        Id of the viscous operator.

    Returns
    -------
    Case
    """
    return Case.make("discrete-gap", field=field, wall=wall, operator=operator, kernel=kernel,
                     h=float(f"{h:.15g}"), dx_over_h=float(f"{dx_over_h:.15g}"),
                     q_max=float(GAP_Q_MAX))


def gap_cases(plan) -> list[Case]:
    """Every gap case of `plan`: field x wall x kernel x dx/h.

    Parameters
    ----------
    plan : Plan
        The resolution of the report (its ``level`` selects :func:`gap_settings`).

    Returns
    -------
    list of Case
    """
    s = gap_settings(plan.level)
    return [gap_case(f, w, k, r) for f in FIELDS_STUDIED for w in WALLS_STUDIED
            for k in s["kernels"] for r in s["dx_over_h"]]
