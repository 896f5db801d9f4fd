"""Gauss-Legendre nodes shared by the continuous integrators (``continuous``, ``takeda_kappa``)."""
import warnings
from functools import lru_cache

import numpy as np

from .._validate import finite
from ..errors import InputError, SphverifyWarning


@lru_cache(maxsize=None)
def gauss_legendre(n: int):
    """(nodes, weights) of the n-point Gauss-Legendre rule on [-1, 1], cached per `n`."""
    return np.polynomial.legendre.leggauss(n)


def tolerance(tol) -> float:
    """`tol` as a float in (0, 1), the relative accuracy of the adaptive integrators.

    Raises
    ------
    InputError
        If `tol` is not a finite number in (0, 1).
    """
    tol = finite("tol", tol)
    if not 0.0 < tol < 1.0:
        raise InputError(f"`tol` must be in (0, 1), got {tol!r}")
    return tol


def raise_order(evaluate, orders, agree, what):
    """``evaluate(n)`` at the Gauss-Legendre orders `orders` in turn until two consecutive ones `agree`.

    Gauss-Legendre converges exponentially on the pieces these integrators use, so the change
    between two orders bounds the error of the lower one.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(n)`` -> ndarray, the integral at order n.
    orders : sequence of int
        Increasing orders, at least two.
    agree : callable
        ``agree(out, prev)`` -> bool, True when the result at an order and the one before agree.
    what : str
        The start of the warning message (who did not converge).

    Returns
    -------
    ndarray
        The result at the first order that agrees with the one before, else at the last order.

    Warns
    -----
    SphverifyWarning
        If no two consecutive orders agree.
    """
    prev = evaluate(orders[0])
    for n in orders[1:]:
        out = evaluate(n)
        if agree(out, prev):
            return out
        prev = out
    warnings.warn(f"{what} at order {orders[-1]}", SphverifyWarning, stacklevel=3)
    return out
