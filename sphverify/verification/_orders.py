r"""Orders and extrapolation from grids, shared by ``convergence``, ``gci`` and ``verdicts``.

Grids are numbered from the finest: `1` finest, `3` coarsest of a triple. The public functions
of the verification layer check their inputs; these helpers take checked arrays.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

__all__ = ["finest_first", "extrapolate", "apparent_order"]


def finest_first(h: np.ndarray, v: np.ndarray):
    """`h` and `v` sorted by increasing `h` (the finest grid first).

    Parameters
    ----------
    h : ndarray
        Resolutions, 1-D (already checked).
    v : ndarray
        One value per `h`.

    Returns
    -------
    (ndarray, ndarray)
        Both sorted by `h`.
    """
    idx = np.argsort(h)
    return h[idx], v[idx]


def extrapolate(f1: float, f2: float, r: float, p: float) -> float:
    r"""Richardson: :math:`f_\text{ext} = f_1 + (f_1 - f_2)/(r^p - 1)`, `f1` on the finer grid.

    Parameters
    ----------
    f1, f2 : float
        The values on the finer and the coarser grid.
    r : float
        Refinement ratio :math:`h_2/h_1 > 1`.
    p : float
        Order of the leading error term, > 0.

    Returns
    -------
    float
        The extrapolated value.
    """
    return f1 + (f1 - f2) / (r ** p - 1.0)


def _log_pow_minus(u: float, s: float) -> float:
    """ln(x**p - s) for u = p ln x > 0, s = ±1, without overflow or cancellation."""
    return u + (math.log(-math.expm1(-u)) if s > 0 else math.log1p(math.exp(-u)))


def apparent_order(h1, h2, h3, f1, f2, f3) -> float:
    r"""Apparent order from three grids (fine `1` to coarse `3`), Celik et al. (2008) eq. (3).

    .. math:: p = \frac{1}{\ln r_{21}}\left[\ln\left|\frac{\varepsilon_{32}}{\varepsilon_{21}}\right|
              + q(p)\right], \quad q(p) = \ln\frac{r_{21}^p - s}{r_{32}^p - s},
              \quad s = \operatorname{sign}\frac{\varepsilon_{32}}{\varepsilon_{21}}

    with :math:`\varepsilon_{ij} = f_j - f_i`. For a constant ratio `q = 0` and `p` is explicit.
    Otherwise the fixed-point equation is solved as the root of
    :math:`F(p) = p\ln r_{21} - q(p) - \ln|\varepsilon_{32}/\varepsilon_{21}|`, which increases
    strictly in `p` (so the root is unique), by Brent's method on a bracket. Celik's plain
    iteration :math:`p \leftarrow` RHS diverges when :math:`\ln r_{32} > 2\ln r_{21}` (its slope is
    about :math:`1 - \ln r_{32}/\ln r_{21}`), e.g. for h = 0.04, 0.05, 0.2.
    Celik et al. take the absolute value of the bracket; we reject a non-positive order instead
    (the absolute value would turn a diverging sequence into a converging one).

    Parameters
    ----------
    h1, h2, h3 : float
        Resolutions, finest first (h1 < h2 < h3).
    f1, f2, f3 : float
        The values at `h1`, `h2`, `h3`.

    Returns
    -------
    float
        The apparent order `p` > 0.

    Raises
    ------
    InputError
        Equal successive values, a sequence that does not converge (p <= 0), or p > 1000.
    """
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0.0 or e32 == 0.0:
        raise InputError("`values` must differ between successive grids to observe an order; "
                         f"got f(h={h1:g}), f(h={h2:g}), f(h={h3:g}) = {f1!r}, {f2!r}, {f3!r}")
    l21, l32 = math.log(h2 / h1), math.log(h3 / h2)
    s = math.copysign(1.0, e32 / e21)
    base = math.log(abs(e32 / e21))
    not_converging = InputError("`values` do not converge on refinement (apparent order <= 0 "
                                f"from {f1!r}, {f2!r}, {f3!r}); no extrapolation exists")
    if math.isclose(l21, l32, rel_tol=1e-12):
        if not base > 0.0:
            raise not_converging
        return base / l21

    def F(p):
        return p * l21 + _log_pow_minus(p * l32, s) - _log_pow_minus(p * l21, s) - base

    lo, hi = 1e-9, 1.0
    if F(lo) >= 0.0:
        raise not_converging
    while F(hi) <= 0.0:
        hi *= 2.0
        if hi > 1e3:
            raise InputError(f"`values`: apparent order above 1000 from {f1!r}, {f2!r}, {f3!r}")
    from scipy.optimize import brentq    # imported here: scipy.optimize is a slow import
    return float(brentq(F, lo, hi, xtol=1e-14, rtol=1e-13))
