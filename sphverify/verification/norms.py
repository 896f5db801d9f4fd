r"""Error norms of a profile over the fluid layer :math:`y \in [y_0, Y]` next to a wall at y = 0."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import choice, finite_array
from ..errors import InputError
from ._inputs import vector
from .convergence import ConvergenceFit, observed_order

__all__ = ["ErrorNorms", "NORMS", "error_norms", "norm_orders"]

NORMS = ("linf", "l2", "l1")


@dataclass(frozen=True)
class ErrorNorms:
    """L-infinity, L2 and L1 norms of a profile error (see :func:`error_norms`)."""

    linf: float
    l2: float
    l1: float

    def __getitem__(self, norm: str) -> float:
        """The norm by id (``"linf"``, ``"l2"``, ``"l1"``).

        Parameters
        ----------
        norm : {"linf", "l2", "l1"}
            The norm's id.
        """
        return getattr(self, choice("norm", norm, NORMS))


def _trapezoid(f: np.ndarray, y: np.ndarray) -> float:
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(y)))


def error_norms(y, computed, exact) -> ErrorNorms:
    r"""Norms of :math:`e(y) = \text{computed}(y) - \text{exact}(y)` over the nodes `y`.

    .. math:: L_\infty = \max_i |e_i|, \qquad
              L_2 = \Big(\int_{y_0}^{Y} e^2\,dy\Big)^{1/2}, \qquad
              L_1 = \int_{y_0}^{Y} |e|\,dy,

    with the integrals taken by the composite trapezoid rule on the given nodes
    (:math:`y_0` = first node, `Y` = last; use :math:`y_0 = 0` for the whole fluid layer).

    Parameters
    ----------
    y : array_like
        Distances from the wall (wall at 0, fluid at y > 0), 1-D, finite, >= 0, strictly
        increasing, at least 2 nodes; any spacing.
    computed : array_like
        The computed profile, shape ``(len(y),)``.
    exact : array_like or float
        The exact profile, broadcast to the shape of `y`.

    Returns
    -------
    ErrorNorms
        In the units of the profile (L∞), times sqrt(length) (L2), times length (L1): the
        integrals are not divided by Y, so a profile error :math:`h^{-1} g(y/h)` gives
        :math:`L_\infty \sim h^{-1}`, :math:`L_2 \sim h^{-1/2}`, :math:`L_1 \sim h^0`.

    Raises
    ------
    InputError
        On fewer than 2 nodes, y < 0, y not strictly increasing, NaN/inf, or a shape mismatch.
    TypeError
        If an input is not numeric.

    Notes
    -----
    The trapezoid rule is exact when the integrand is linear between nodes and has error
    :math:`O(\Delta y^2)` for a smooth one. `|e|` has kinks where `e` changes sign, which cost a
    higher-order rule such as Simpson's its advantage, hence the simpler rule; `L∞` is taken
    on the nodes only. Resolve the near-wall layer with nodes finer than h.

    Examples
    --------
    >>> y = np.linspace(0.0, 1.0, 3)
    >>> n = error_norms(y, y, 0.0)        # e = y on [0, 1]: L1 = 1/2 exactly
    >>> n.linf, n.l1
    (1.0, 0.5)
    """
    y = finite_array("y", vector("y", y, None))
    if y.size < 2:
        raise InputError(f"`y` must have at least 2 nodes, got {y.size}")
    if (y < 0).any():
        i = int(np.argmax(y < 0))
        raise InputError(f"`y` must be >= 0 (wall at 0, fluid at y > 0); element {i} is {y[i]!r}")
    if not (np.diff(y) > 0).all():
        i = int(np.argmax(np.diff(y) <= 0))
        raise InputError(f"`y` must be strictly increasing; y[{i}] = {y[i]!r}, y[{i + 1}] = {y[i + 1]!r}")
    c = finite_array("computed", vector("computed", computed, y.size))
    try:
        ex = np.asarray(exact, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"`exact` must be a number or an array of numbers, got {type(exact).__name__}") from None
    if ex.ndim > 1 or ex.size not in (1, y.size):
        raise InputError(f"`exact` must be a number or have the shape of `y` {y.shape}, got shape {ex.shape}")
    ex = finite_array("exact", np.broadcast_to(ex.reshape(-1), y.shape))
    e = c - ex
    return ErrorNorms(linf=float(np.max(np.abs(e))), l2=float(np.sqrt(_trapezoid(e * e, y))),
                      l1=_trapezoid(np.abs(e), y))


def norm_orders(h, norms) -> dict[str, ConvergenceFit]:
    r"""Rate of each norm in h: ``{"linf": fit, "l2": fit, "l1": fit}``, one fit per norm.

    Parameters
    ----------
    h : array_like
        Resolutions, as for :func:`observed_order`.
    norms : sequence of ErrorNorms
        One per h.

    Returns
    -------
    dict of str to ConvergenceFit
        A negative order means the norm grows as h -> 0.

    Raises
    ------
    InputError
        As :func:`observed_order`, or if `norms` does not have one entry per h.
    """
    norms = list(norms)
    if len(norms) != np.size(h):
        raise InputError(f"`norms` must have one entry per h ({np.size(h)}), got {len(norms)}")
    return {k: observed_order(h, [n[k] for n in norms]) for k in NORMS}
