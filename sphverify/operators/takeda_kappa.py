r"""Takeda's imaginary particles as a continuous boundary integral: the wall coefficient kappa(d).

A fluid particle at distance d from a wall moving with U_w sees, at depth
:math:`\delta` beyond the wall, the imaginary velocity
:math:`\tilde u = U_w - (\delta/d)(u - U_w)` (``walls._jit.mirror_rule``). Its
contribution to :math:`L u = c\int (u - \tilde u)\,g(\mathbf e)\,F(s)\,dA'`,
:math:`F = (1/s)\,dW/ds`, is :math:`(u - U_w)` times

.. math:: \kappa(d) = c\int_{y'<0}\Bigl(1 + \frac{|y'|}{d}\Bigr)\,g(\mathbf e)\,F(s)\,dA',
          \qquad s = |(x', y') - (0, d)|,

which depends on d alone. In polar coordinates about the particle,
:math:`x' = s\cos\theta`, :math:`y' = d - s\sin\theta`: the wall region is
:math:`\sin\theta > d/s`, and there :math:`1 + |y'|/d = s\sin\theta/d`. The
angular integral with :math:`\gamma = \cos\theta` is
:math:`\int\sin\theta\,g\,d\theta = \int_{-\gamma_0}^{\gamma_0} g(\gamma)\,d\gamma =
\Theta(\gamma_0)`, :math:`\gamma_0 = \sqrt{1 - d^2/s^2}` (MVT: :math:`2\gamma_0`,
MCGVT: :math:`\tfrac23\gamma_0^3`). With :math:`F = \sigma_2 h^{-4}\,\varphi(q)`,
:math:`\varphi = w'(q)/q`, a = d/h, and :math:`t = \sqrt{q^2 - a^2}` (so q dq = t dt),

.. math:: \kappa(d) = \frac{c\,\sigma_2}{h^2}\,K(a), \qquad
          K(a) = \frac1a\int_0^{\sqrt{R^2 - a^2}} \varphi(q)\,q\,\Theta(t/q)\,t\,dt,
          \qquad q = \sqrt{a^2 + t^2},

with R the kernel's radius; K = 0 for a >= R. K < 0 because :math:`\varphi < 0`.
For the untruncated Gaussian (MVT) this is :math:`K = -\sqrt\pi\,e^{-a^2}/a`.

References
----------
.. [1] H. Takeda, S. M. Miyama, M. Sekiya, Prog. Theor. Phys. 92 (1994) 939-960.
.. [2] J. P. Morris, P. J. Fox, Y. Zhu, J. Comput. Phys. 136 (1997) 214-226.
"""
from __future__ import annotations

import math

import numpy as np
from .._jit import njit
from .._validate import finite_array, positive
from ..errors import InputError
from ..kernels import KERNELS
from ..kernels._jit import shape_derivative_over_q
from . import OPERATORS
from ._jit import direction_weight
from ._polar_jit import graded_edges
from ._quadrature import gauss_legendre, raise_order, tolerance
from ._records import kernel_quadrature

__all__ = ["takeda_coefficient"]

#: Gauss-Legendre orders tried in turn until two agree within `tol`.
_ORDERS = (12, 16, 24, 32, 48, 64)


@njit(error_model="numpy")
def _angular(operator_code, g0, xg, wg):
    """Theta(g0) = integral of g over the chord [-g0, g0] of cos(theta).

    Gauss-Legendre with the nodes ``xg`` (two suffice: g is a polynomial of
    degree <= 2 in cos(theta) for both operators, and two nodes are exact to degree 3).
    """
    acc = 0.0
    for i in range(xg.size):
        acc += wg[i] * direction_weight(operator_code, g0 * xg[i])
    return g0 * acc


@njit(error_model="numpy")
def _reduced(a, kernel, operator_code, radial, angular):
    """K(a) of the module docstring, by Gauss-Legendre on pieces of t.

    `kernel` is the ``_records.KernelQuadrature``; `radial` and `angular` the Gauss-Legendre
    (nodes, weights) in t and on the chord of cos(theta).

    The pieces next to t = 0 are graded geometrically from t = a (``_polar_jit.graded_edges``):
    the integrand has branch points (or poles, MCGVT) at t = +-i a, close to the real axis when a << R.
    """
    record, radius_q, breaks_q = kernel.record, kernel.radius_q, kernel.breaks_q
    xr, wr = radial
    xg, wg = angular
    if a >= radius_q:
        return 0.0
    T = math.sqrt((radius_q - a) * (radius_q + a))
    e = graded_edges(a, T, breaks_q, 1.0)
    acc = 0.0
    lo = 0.0
    for ie in range(e.size):
        hi = e[ie]
        if hi > lo:
            half = 0.5 * (hi - lo)
            for i in range(xr.size):
                t = lo + half * (xr[i] + 1.0)
                q = math.sqrt(a * a + t * t)
                acc += (half * wr[i] * shape_derivative_over_q(record, q) * q
                        * _angular(operator_code, t / q, xg, wg) * t)
            lo = hi
    return acc / a


@njit(error_model="numpy")
def _reduced_profile(a, kernel, operator_code, radial, angular, scale, out):
    for i in range(a.size):
        out[i] = scale * _reduced(a[i], kernel, operator_code, radial, angular)


def _profile(op, kern, h, a, order):
    out = np.empty(a.size)
    _reduced_profile(a, kernel_quadrature(kern), op.code, gauss_legendre(order), gauss_legendre(2),
                     op.prefactor(2) * kern.norm(2) / h**2, out)
    return out


def takeda_coefficient(operator, kernel, h, d, *, tol=1e-12):
    r"""Wall coefficient kappa(d) of Takeda's imaginary particles as a continuous integral.

    .. math:: \kappa(d) = c\int_{y'<0}\Bigl(1 + \frac{|y'|}{d}\Bigr)\,g(\mathbf e)\,
              \frac{1}{s}\frac{dW}{ds}(s)\,dx'\,dy', \qquad s = |(x', y') - (0, d)|,

    so that the wall part of the SPH Laplacian of a particle at distance d
    from a wall with velocity U_w is :math:`\kappa(d)\,(u - U_w)`; MVT: c = 2,
    g = 1; MCGVT: c = 8, g = e_x^2 (see the module docstring for the reduction
    to one integral). kappa < 0, and kappa = 0 exactly for d >= R h, R the
    kernel's support (for the untruncated Gaussian its quadrature radius 9,
    beyond which the neglected tail is below e^{-81}).

    Parameters
    ----------
    operator, kernel : str or model object
        Ids (``OPERATORS.ids()``, ``KERNELS.ids()``) or the objects.
    h : float
        Smoothing length, finite and > 0.
    d : array_like
        Distances from the wall, each finite and > 0 (units of h).
    tol : float
        Relative accuracy, in (0, 1): the Gauss-Legendre order is raised until
        two orders agree within ``tol * |kappa|``.

    Returns
    -------
    ndarray
        kappa(d), shape ``np.shape(d)``, units 1/length^2.

    Raises
    ------
    InputError
        If `h` is not finite and > 0, any `d` is not finite and > 0, `tol`
        is not in (0, 1), or an id is unknown.

    Warns
    -----
    SphverifyWarning
        If order 64 does not reach `tol`.

    References
    ----------
    .. [1] H. Takeda, S. M. Miyama, M. Sekiya, Prog. Theor. Phys. 92 (1994) 939-960.
    """
    op = OPERATORS.resolve(operator, "operator")
    kern = KERNELS.resolve(kernel, "kernel")
    h = positive("h", h)
    tol = tolerance(tol)
    da = finite_array("d", d)
    bad = ~(da > 0.0)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InputError(f"`d` must be > 0 (distance from the wall, fluid side); "
                         f"element {idx} is {da[idx]!r}")
    a = np.ascontiguousarray(da.ravel() / h)
    out = raise_order(lambda n: _profile(op, kern, h, a, n), _ORDERS,
                      lambda out, prev: np.all(np.abs(out - prev) <= tol * np.abs(out)),
                      f"takeda_coefficient did not reach tol={tol:g}")
    return out.reshape(da.shape)
