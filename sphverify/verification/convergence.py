r"""Observed order of accuracy and Richardson extrapolation from results at several h.

Conventions: `h` is the resolution parameter (smoothing length or spacing), > 0; an
error is a magnitude :math:`e \ge 0`; "order" is the exponent `p` in :math:`e \approx C h^p`,
so a converging method has ``p > 0`` and a diverging one ``p < 0``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ._inputs import ladder, nonnegative_samples, samples
from ._orders import apparent_order, extrapolate, finest_first

__all__ = ["ConvergenceFit", "Extrapolation", "observed_order", "local_orders", "richardson"]


@dataclass(frozen=True)
class ConvergenceFit:
    """Least-squares power law :math:`e \\approx C h^p` through (h, error) pairs.

    Attributes
    ----------
    h, errors : tuple of float
        The data as given (same order as the input).
    order : float
        Fitted slope `p` of :math:`\\log e` against :math:`\\log h`; ``inf`` when the error
        vanishes at the finest h and fewer than two non-zero errors remain.
    order_ci : tuple of float or None
        Two-sided confidence interval of `order`; None when it cannot be formed (two fitted
        points leave no degree of freedom).
    constant : float
        `C` (``exp`` of the intercept); 0 when `order` is ``inf``.
    local_orders : tuple of float
        :math:`\\log(e_i/e_{i+1}) / \\log(h_i/h_{i+1})` for successive pairs, ``len(h) - 1``
        entries; ``inf``/``-inf`` when one error of the pair is zero, ``nan`` when both are.
    asymptotic : bool or None
        Whether every local order lies within `asymptotic_tol` of `order` (the points are in
        the asymptotic range); None when there is a single local order to compare.
    excluded : tuple of float
        The h values whose error is exactly zero and so could not enter the log-log fit.
    confidence : float
        Confidence level of `order_ci`.
    """

    h: tuple
    errors: tuple
    order: float
    order_ci: tuple | None
    constant: float
    local_orders: tuple
    asymptotic: bool | None
    excluded: tuple
    confidence: float

    @property
    def half_width(self) -> float | None:
        """Half the width of `order_ci`, or None without an interval."""
        if self.order_ci is None:
            return None
        return 0.5 * (self.order_ci[1] - self.order_ci[0])


@dataclass(frozen=True)
class Extrapolation:
    """Richardson-extrapolated limit of a sequence of values.

    Attributes
    ----------
    value : float
        Estimate of the h -> 0 limit.
    order : float
        The order used: given by the caller, or observed from three grids.
    observed : bool
        True when `order` was observed from the data rather than assumed.
    h, values : tuple of float
        The grids used, finest first.
    """

    value: float
    order: float
    observed: bool
    h: tuple
    values: tuple


def local_orders(h, errors) -> np.ndarray:
    r"""Order between successive pairs, :math:`p_i = \ln(e_i/e_{i+1}) / \ln(h_i/h_{i+1})`.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    errors : array_like
        Error magnitudes, >= 0, one per h.

    Returns
    -------
    ndarray
        Shape ``(len(h) - 1,)``. A pair with one zero error gives ``±inf`` (the error vanished
        or appeared); a pair of zeros gives ``nan`` (no order is defined).

    Raises
    ------
    InputError
        On fewer than 2 points, h <= 0 or not strictly monotone, negative or non-finite errors.
    """
    h = ladder("h", h)
    e = nonnegative_samples("errors", errors, h.size)
    return _local_orders(h, e)


def _local_orders(h: np.ndarray, e: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):   # zeros map to ±inf / nan on purpose
        return np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:])


def observed_order(h, errors, *, asymptotic_tol=0.1, confidence=0.95) -> ConvergenceFit:
    r"""Observed order of accuracy: least-squares slope of :math:`\ln e` against :math:`\ln h`.

    .. math:: \ln e_i = \ln C + p \ln h_i + \varepsilon_i, \qquad
              \hat p = \frac{S_{xy}}{S_{xx}}, \qquad
              \hat p \pm t_{(1+\gamma)/2,\,m-2}\,\sqrt{\frac{\sum_i \hat\varepsilon_i^2}{(m-2) S_{xx}}}

    with :math:`x = \ln h`, :math:`y = \ln e`, `m` fitted points and confidence level
    :math:`\gamma` (Student's t quantile, as for any least-squares slope).

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone (either direction), at least 2.
    errors : array_like
        Error magnitudes, finite and >= 0, one per h.
    asymptotic_tol : float, optional
        Largest allowed distance of a local order from the fitted order for the data to count
        as in the asymptotic range.
    confidence : float, optional
        Confidence level of the interval, in (0, 1).

    Returns
    -------
    ConvergenceFit

    Raises
    ------
    InputError
        On fewer than 2 points, h <= 0, h not strictly monotone, NaN/inf, negative errors, a
        length mismatch, or when only a coarse error is non-zero (no order can be fitted).
    TypeError
        If an input is not numeric.

    Notes
    -----
    A zero error (exact at that h) has no logarithm. Zero errors are left out of the fit and
    listed in ``excluded``; the local orders next to them are ``±inf``. If fewer than two
    non-zero errors remain and the finest error is zero, the method is exact on refinement:
    ``order = inf``, ``constant = 0`` and no interval. With exactly two fitted points the
    line passes through both and there is no interval (``order_ci = None``); with exact
    power-law data the interval has zero width.

    References
    ----------
    .. [1] P. J. Roache, Verification and Validation in Computational Science and
       Engineering, Hermosa, 1998, ch. 5 (observed order from systematic refinement).

    Examples
    --------
    >>> fit = observed_order([0.1, 0.05, 0.025], [3 * 0.1**2, 3 * 0.05**2, 3 * 0.025**2])
    >>> bool(np.isclose(fit.order, 2.0) and np.isclose(fit.constant, 3.0))
    True
    """
    h = ladder("h", h)
    e = nonnegative_samples("errors", errors, h.size)
    if not 0.0 < confidence < 1.0:
        raise InputError(f"`confidence` must be in (0, 1), got {confidence!r}")
    loc = _local_orders(h, e)
    pos = e > 0
    excluded = tuple(float(x) for x in h[~pos])
    common = dict(h=tuple(map(float, h)), errors=tuple(map(float, e)),
                  local_orders=tuple(map(float, loc)), excluded=excluded, confidence=confidence)
    if pos.sum() < 2:
        if e[np.argmin(h)] == 0.0:
            return ConvergenceFit(order=math.inf, order_ci=None, constant=0.0,
                                  asymptotic=None if loc.size < 2 else False, **common)
        raise InputError("`errors` has fewer than two non-zero entries and the finest is not zero; "
                         f"no order can be fitted from {tuple(map(float, e))}")
    x, y = np.log(h[pos]), np.log(e[pos])
    m = x.size
    xm, ym = x.mean(), y.mean()
    sxx = float(((x - xm) ** 2).sum())
    p = float(((x - xm) * (y - ym)).sum() / sxx)
    log_c = ym - p * xm
    ci = None
    if m > 2:
        from scipy.special import stdtrit      # Student t quantile; scipy.stats is a slow import
        resid = y - (log_c + p * x)
        se = math.sqrt(float((resid ** 2).sum()) / ((m - 2) * sxx))
        half = float(stdtrit(m - 2, 0.5 * (1.0 + confidence))) * se
        ci = (p - half, p + half)
    asymptotic = None if loc.size < 2 else bool(np.all(np.abs(loc - p) <= asymptotic_tol))
    return ConvergenceFit(order=p, order_ci=ci, constant=float(math.exp(log_c)),
                          asymptotic=asymptotic, **common)


def richardson(h, values, *, order=None) -> Extrapolation:
    r"""Richardson extrapolation of values computed at several h to h -> 0.

    .. math:: f_\text{ext} = f_1 + \frac{f_1 - f_2}{r_{21}^{\,p} - 1}, \qquad r_{21} = h_2/h_1,

    from the two finest grids (1 finest). With `order` None, `p` is the apparent order of the
    three finest grids, Celik et al. (2008) eq. (3) (any refinement ratios).

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone; at least 2 (3 when `order` is None).
    values : array_like
        Finite values, one per h.
    order : float, optional
        Known order `p` > 0 of the leading error term.

    Returns
    -------
    Extrapolation

    Raises
    ------
    InputError
        On bad `h`/`values`, `order` <= 0, or (order observed) equal successive values or a
        sequence that does not converge.

    Notes
    -----
    Exact when :math:`f(h) = f_0 + C h^p` with the given `p`; with the observed order it is
    exact for that form on any three grids.

    References
    ----------
    .. [1] L. F. Richardson, Phil. Trans. R. Soc. A 210 (1911) 307-357.
    .. [2] I. B. Celik et al., J. Fluids Eng. 130 (2008) 078001, eqs. (3)-(4).

    Examples
    --------
    >>> hs = np.array([0.2, 0.1, 0.05])
    >>> ext = richardson(hs, 1.0 + 4.0 * hs**3)
    >>> bool(np.isclose(ext.value, 1.0) and np.isclose(ext.order, 3.0))
    True
    """
    hmin = 3 if order is None else 2
    h = ladder("h", h, hmin)
    v = samples("values", values, h.size)
    hs, vs = finest_first(h, v)
    if order is None:
        p = apparent_order(*hs[:3], *vs[:3])
    else:
        p = float(order)
        if not (math.isfinite(p) and p > 0):
            raise InputError(f"`order` must be finite and > 0, got {order!r}")
    n = 3 if order is None else 2
    value = extrapolate(float(vs[0]), float(vs[1]), float(hs[1] / hs[0]), p)
    return Extrapolation(value=value, order=p, observed=order is None,
                         h=tuple(map(float, hs[:n])), values=tuple(map(float, vs[:n])))
