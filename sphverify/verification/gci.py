r"""Roache's Grid Convergence Index in the form of Celik et al. (2008).

Grids are numbered from the finest: `1` finest, `3` coarsest of a triple; :math:`r_{21} = h_2/h_1`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ._inputs import ladder, samples
from ._orders import apparent_order, extrapolate, finest_first

__all__ = ["GCIResult", "gci"]

#: Roache's safety factors: three or more grids observe the order, two grids assume it.
FS_OBSERVED, FS_ASSUMED = 1.25, 3.0


@dataclass(frozen=True)
class GCIResult:
    """Fine-grid GCI of the finest pair.

    Attributes
    ----------
    h, values : tuple of float
        Grids and values used, finest first (three, or two when the order was assumed).
    ratios : tuple of float
        Refinement ratios :math:`r_{21}` (and :math:`r_{32}`), each > 1.
    order : float
        Apparent order `p` of the finest triple, or the assumed order.
    observed : bool
        True when `order` was observed from the data.
    extrapolated : float
        :math:`\\phi_\\text{ext}^{21}` (Celik eq. 4).
    approx_rel_error : float
        :math:`e_a^{21} = |(\\phi_1 - \\phi_2)/\\phi_1|` (eq. 5a).
    extrapolated_rel_error : float
        :math:`e_\\text{ext}^{21} = |(\\phi_\\text{ext}^{21} - \\phi_1)/\\phi_\\text{ext}^{21}|` (eq. 5b).
    gci_fine : float
        :math:`\\mathrm{GCI}^{21}_\\text{fine} = F_s e_a^{21}/(r_{21}^p - 1)` (eq. 5c), a fraction of
        :math:`|\\phi_1|` (multiply by 100 for per cent).
    band : float
        The same band in the units of the values, :math:`F_s |\\phi_1 - \\phi_2|/(r_{21}^p - 1)`.
    safety_factor : float
        :math:`F_s`: 1.25 with an observed order, 3 with an assumed one, unless overridden.
    oscillatory : bool or None
        True when :math:`\\varepsilon_{32}/\\varepsilon_{21} < 0` (oscillatory convergence);
        None for two grids.
    orders : tuple of float
        Apparent order of every consecutive triple, finest triple first (one entry for three
        grids, empty for two).
    asymptotic : bool or None
        With four or more grids: whether all `orders` lie within `asymptotic_tol` of `order`;
        None otherwise (three grids determine `p` exactly, so they cannot check it).
    """

    h: tuple
    values: tuple
    ratios: tuple
    order: float
    observed: bool
    extrapolated: float
    approx_rel_error: float
    extrapolated_rel_error: float
    gci_fine: float
    band: float
    safety_factor: float
    oscillatory: bool | None
    orders: tuple
    asymptotic: bool | None


def gci(h, values, *, order=None, safety_factor=None, asymptotic_tol=0.1) -> GCIResult:
    r"""Grid Convergence Index of the finest of several systematically refined grids.

    .. math:: \mathrm{GCI}^{21}_\text{fine} = \frac{F_s\,e_a^{21}}{r_{21}^{\,p} - 1}, \qquad
              e_a^{21} = \left|\frac{\phi_1 - \phi_2}{\phi_1}\right|,

    with the apparent order `p` from the three finest grids (Celik et al. eq. 3, solved by
    its fixed-point equation when :math:`r_{21} \ne r_{32}`) and :math:`F_s = 1.25`; or, for a
    two-grid study, the assumed `order` and :math:`F_s = 3` (Roache 1994).

    Parameters
    ----------
    h : array_like
        Representative grid sizes (for SPH, the smoothing length or the spacing), 1-D, > 0,
        strictly monotone, any refinement ratios; at least 3 grids, or exactly 2 with `order`.
    values : array_like
        The computed quantity :math:`\phi` on each grid, finite; :math:`\phi_1 \ne 0`.
    order : float, optional
        Assumed (formal) order for a two-grid study. Not accepted with three or more grids,
        whose order is observed.
    safety_factor : float, optional
        Overrides :math:`F_s`.
    asymptotic_tol : float, optional
        Allowed spread of the triple orders for `asymptotic` (four or more grids).

    Returns
    -------
    GCIResult

    Raises
    ------
    InputError
        Fewer than 3 grids without `order` (2 with it), `order` with more than 2 grids, bad
        `h` or `values`, :math:`\phi_1 = 0`, equal successive values, or a diverging sequence.

    Notes
    -----
    Celik et al. take the absolute value in eq. (3); a non-positive apparent order is rejected
    here instead, because the GCI of a diverging sequence is meaningless. Roache's check
    :math:`\mathrm{GCI}_{32} \approx r^p\,\mathrm{GCI}_{21}` holds identically when `p` comes from
    the same three grids, so the asymptotic check needs a fourth grid (`orders`).

    References
    ----------
    .. [1] P. J. Roache, J. Fluids Eng. 116 (1994) 405-413.
    .. [2] P. J. Roache, Verification and Validation in Computational Science and Engineering,
       Hermosa, 1998.
    .. [3] I. B. Celik, U. Ghia, P. J. Roache, C. J. Freitas, H. Coleman, P. E. Raad,
       J. Fluids Eng. 130 (2008) 078001, eqs. (1)-(5), Table 1.

    Examples
    --------
    Celik et al. (2008), Table 1, first column (2-D grids of 18000, 8000 and 4500 cells):

    >>> res = gci(np.array([18000, 8000, 4500]) ** -0.5, [6.063, 5.972, 5.863])
    >>> round(res.order, 2), round(res.extrapolated, 3), round(100 * res.gci_fine, 1)
    (1.53, 6.168, 2.2)
    """
    if order is None:
        hh = ladder("h", h, 3)
    else:
        hh = ladder("h", h, 2)
        if hh.size != 2:
            raise InputError(f"`order` is for a two-grid study; with {hh.size} grids the order is "
                             "observed, so leave `order` out")
        order = float(order)
        if not (math.isfinite(order) and order > 0):
            raise InputError(f"`order` must be finite and > 0, got {order!r}")
    v = samples("values", values, hh.size)
    hs, vs = finest_first(hh, v)
    f = [float(x) for x in vs]
    if f[0] == 0.0:
        raise InputError("`values`: the finest value is 0, so the relative GCI is undefined; "
                         "use `band` of a shifted quantity or a non-zero reference")
    r21 = float(hs[1] / hs[0])
    if order is None:
        orders = tuple(apparent_order(*hs[i:i + 3], *vs[i:i + 3]) for i in range(hs.size - 2))
        p, fs = orders[0], FS_OBSERVED
        ratios = (r21, float(hs[2] / hs[1]))
        oscillatory = (f[2] - f[1]) / (f[1] - f[0]) < 0
        n = 3
        asymptotic = None if len(orders) < 2 else bool(np.all(np.abs(np.array(orders) - p) <= asymptotic_tol))
    else:
        p, fs, ratios, oscillatory, orders, asymptotic, n = order, FS_ASSUMED, (r21,), None, (), None, 2
    if safety_factor is not None:
        fs = float(safety_factor)
        if not (math.isfinite(fs) and fs > 0):
            raise InputError(f"`safety_factor` must be finite and > 0, got {safety_factor!r}")
    ext = extrapolate(f[0], f[1], r21, p)
    denom = r21 ** p - 1.0
    e_a = abs((f[0] - f[1]) / f[0])
    return GCIResult(
        h=tuple(map(float, hs[:n])), values=tuple(f[:n]), ratios=ratios, order=p,
        observed=order is None, extrapolated=ext, approx_rel_error=e_a,
        extrapolated_rel_error=abs((ext - f[0]) / ext) if ext != 0.0 else math.inf,
        gci_fine=fs * e_a / denom,
        band=fs * abs(f[0] - f[1]) / denom, safety_factor=fs, oscillatory=oscillatory,
        orders=orders, asymptotic=asymptotic)
