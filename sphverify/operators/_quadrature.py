"""Gauss-Legendre nodes shared by the continuous integrators (``continuous``, ``takeda_kappa``)."""
from functools import lru_cache

import numpy as np

from .._validate import finite
from ..errors import InputError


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
