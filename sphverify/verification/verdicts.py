r"""Behaviour of a sequence v(h) against its exact value: converges, stagnates or diverges."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ._inputs import finite, ladder, samples
from ._orders import apparent_order, extrapolate, finest_first
from .convergence import ConvergenceFit, observed_order

__all__ = ["Verdict", "BEHAVIOURS", "classify"]

BEHAVIOURS = ("converges", "stagnates", "diverges")


@dataclass(frozen=True)
class Verdict:
    """What the error :math:`e(h) = |v(h) - v_\\text{exact}|` does as h -> 0.

    Attributes
    ----------
    behaviour : str
        ``"converges"``, ``"stagnates"`` or ``"diverges"``.
    order : float or None
        converges: `p` in :math:`e \\approx C h^p` (``inf`` if exact at the finest h);
        diverges: `p` in :math:`e \\approx C h^{-p}` (so > 0); stagnates: None.
    order_ci : tuple of float or None
        Confidence interval of `order` (None with two points, or for stagnates).
    limit : float
        Estimated :math:`\\lim_{h\\to 0} e(h)`: 0 for converges, > 0 for stagnates, ``inf``
        for diverges.
    fit : ConvergenceFit
        The log-log fit of the errors the verdict was read from.
    values : tuple of float
        The values as given.
    exact : float
        The exact value.
    """

    behaviour: str
    order: float | None
    order_ci: tuple | None
    limit: float
    fit: ConvergenceFit
    values: tuple
    exact: float

    def describe(self) -> str:
        """One phrase: ``converges at order 2.01``, ``stagnates at error 0.5``, ..."""
        if self.behaviour == "stagnates":
            return f"stagnates at error {self.limit:.4g}"
        word = "at order" if self.behaviour == "converges" else "like h^-p, p ="
        return f"{self.behaviour} {word} {self.order:.3g}"


def _error_limit(hs: np.ndarray, vs: np.ndarray, exact: float) -> float | None:
    """Richardson estimate of lim |v - exact| from the three finest points; None if unavailable.

    Signed values are extrapolated when they approach their limit monotonically. Values that
    alternate about the limit do not follow f0 + C h^p, so their error magnitudes are
    extrapolated instead (to 0 for an error C h^p of alternating sign).
    """
    if hs.size < 3:
        return None
    if vs[1] == vs[0]:                   # the two finest agree: the sequence has settled there
        return abs(float(vs[0]) - exact)
    f = vs[:3]
    if (f[2] - f[1]) * (f[1] - f[0]) < 0:
        f, exact = np.abs(f - exact), 0.0
    try:
        p = apparent_order(*hs[:3], *f)
    except InputError:                   # no convergent triple (coarse pair equal, or diverging)
        return None
    return abs(extrapolate(float(f[0]), float(f[1]), float(hs[1] / hs[0]), p) - exact)


def classify(h, values, exact, *, flat=0.1, limit_fraction=0.5, confidence=0.95) -> Verdict:
    r"""Classify the error of a sequence of values as h -> 0.

    The error :math:`e_i = |v_i - v_\text{exact}|` is fitted as :math:`e \approx C h^s`
    (:func:`observed_order`), and the h -> 0 limit of `v` is estimated by Richardson
    extrapolation of the three finest values with their apparent order,
    :math:`E = |v_\text{ext} - v_\text{exact}|` (the three finest errors instead, if the
    values alternate about their limit). Then

    - ``diverges`` if :math:`s < -\text{flat}` (the error grows like :math:`h^{-p}`, `p = -s`);
    - ``stagnates`` if :math:`|s| \le \text{flat}`, or if :math:`E > \text{limit\_fraction}\cdot
      e_\text{finest}` (most of the finest error does not go away on refinement);
    - ``converges`` otherwise, with order `s`.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    values : array_like
        Computed values, finite, one per h (plain numbers; e.g. a Laplacian at y = 0).
    exact : float
        The exact value, finite.
    flat : float, optional
        Largest slope magnitude that counts as no trend at all.
    limit_fraction : float, optional
        Share of the finest error that an extrapolated non-zero limit must exceed to call the
        sequence stagnating although its slope is positive, in (0, 1].
    confidence : float, optional
        Confidence level of `order_ci`.

    Returns
    -------
    Verdict

    Raises
    ------
    InputError
        On fewer than 2 points, bad h, non-finite values or exact, or bad thresholds.

    Notes
    -----
    A zero error at the finest h is a converging (exact) result with ``order = inf``; zero
    errors elsewhere are left out of the fit (see :func:`observed_order`). For ``stagnates``
    the limit is `E` when it can be extrapolated, else the finest error. With two points no
    extrapolation is possible and the slope alone decides.

    Examples
    --------
    An error tending to 0.5 reads as a slope of about 0.3 on a coarse ladder, yet stagnates:

    >>> hs = np.array([0.1, 0.05, 0.025])
    >>> v = classify(hs, 1.0 + 0.5 + 5.0 * hs, 1.0)
    >>> v.behaviour, round(v.limit, 6)
    ('stagnates', 0.5)
    """
    hh = ladder("h", h)
    v = samples("values", values, hh.size)
    exact = finite("exact", exact)
    if not flat >= 0:
        raise InputError(f"`flat` must be >= 0, got {flat!r}")
    if not 0 < limit_fraction <= 1:
        raise InputError(f"`limit_fraction` must be in (0, 1], got {limit_fraction!r}")
    fit = observed_order(hh, np.abs(v - exact), confidence=confidence)
    common = dict(fit=fit, values=tuple(map(float, v)), exact=exact)
    hs, vs = finest_first(hh, v)
    e_finest = abs(float(vs[0]) - exact)
    if e_finest == 0.0:
        return Verdict("converges", math.inf, None, 0.0, **common)
    s = fit.order
    if s < -flat:
        ci = None if fit.order_ci is None else (-fit.order_ci[1], -fit.order_ci[0])
        return Verdict("diverges", -s, ci, math.inf, **common)
    limit = _error_limit(hs, vs, exact)
    if abs(s) <= flat or (limit is not None and limit > limit_fraction * e_finest):
        return Verdict("stagnates", None, None, e_finest if limit is None else limit, **common)
    return Verdict("converges", s, fit.order_ci, 0.0, **common)
