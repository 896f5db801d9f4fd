r"""Closed form of the continuous Laplacian for the Gaussian and polynomial fields.

With the line weights :math:`A(\eta)` of ``_gaussian_line_jit`` the Laplacian is

.. math:: \frac{L(y)}{c} = -\sum_{k\ge1} a_k P_k + f(y) N_0
          - \sum_j b_j \sum_{i\le j}\binom{j}{i} y^{j-i} N_i,

where :math:`a_k = f^{(k)}(y)/k!`, the wall extension is :math:`\tilde u(y') = \sum_j b_j y'^j`,
:math:`N_i = \int_{-\infty}^{-y}\eta^i A\,d\eta = (-1)^i T_i(y)`, :math:`P_k = m_k - N_k`,
:math:`m_k = (1 + (-1)^k) T_k(0)` and :math:`T_k(y) = \int_y^\infty t^k A(t)\,dt`:

.. math:: T_k^{mvt} = -\frac{2h^{k-2}}{\sqrt\pi} J_k(a), \qquad
          T_k^{mcgvt} = -\frac{2h^{k-2}}{\pi}\left(\sqrt\pi J_k(a) - \pi E_{k+1}(a)\right),
          \qquad a = y/h,

with the repeated-erfc integrals :math:`J_k(a) = \int_a^\infty t^k e^{-t^2} dt`
(:math:`J_0 = \tfrac{\sqrt\pi}{2}\mathrm{erfc}\,a`, :math:`J_1 = \tfrac12 e^{-a^2}`,
:math:`J_k = \tfrac12(a^{k-1}e^{-a^2} + (k-1)J_{k-2})`) and
:math:`E_n(a) = \int_a^\infty t^n \mathrm{erfc}\,t\,dt
= \frac{2 J_{n+1}(a)}{\sqrt\pi (n+1)} - \frac{a^{n+1}\mathrm{erfc}\,a}{n+1}`
(:math:`J_k = \tfrac{k!}{2}\,\cdot` a multiple of :math:`i^k\mathrm{erfc}` plus exponentials).
"""
from __future__ import annotations

import math

import numpy as np

_SQRT_PI = math.sqrt(math.pi)


def _J(a: np.ndarray, kmax: int) -> np.ndarray:
    """J_k(a) for k = 0..kmax, shape (kmax + 1, a.size); upward recurrence (all terms >= 0)."""
    from scipy.special import erfc    # here, not at the top: importing scipy.special takes ~0.4 s
    J = np.empty((kmax + 1, a.size))
    e = np.exp(-a * a)
    J[0] = 0.5 * _SQRT_PI * erfc(a)
    if kmax >= 1:
        J[1] = 0.5 * e
    for k in range(2, kmax + 1):
        J[k] = 0.5 * (a ** (k - 1) * e + (k - 1) * J[k - 2])
    return J


def _T(operator_code: int, y: np.ndarray, h: float, kmax: int) -> np.ndarray:
    """T_k(y) = integral_y^inf t^k A(t) dt for k = 0..kmax."""
    from scipy.special import erfc    # loaded on first use (as in _J)
    a = y / h
    J = _J(a, kmax + 2)
    k = np.arange(kmax + 1)[:, None]
    hk = h ** (k - 2.0)
    if operator_code == 0:
        return -2.0 * hk / _SQRT_PI * J[: kmax + 1]
    n = k + 1  # E_{k+1}
    E = 2.0 * J[2 : kmax + 3] / (_SQRT_PI * (n + 1)) - a ** (n + 1) * erfc(a) / (n + 1)
    return -2.0 * hk / math.pi * (_SQRT_PI * J[: kmax + 1] - math.pi * E)


def taylor_coefficients(poly: np.ndarray, y: np.ndarray) -> np.ndarray:
    """a_k(y) = f^(k)(y)/k! for a polynomial with coefficients `poly`; shape (deg+1, y.size)."""
    n = poly.size
    out = np.zeros((n, y.size))
    for k in range(n):
        for j in range(k, n):
            out[k] += math.comb(j, k) * poly[j] * y ** (j - k)
    return out


def gaussian_closed(operator_code: int, poly: np.ndarray, wall_poly: np.ndarray, y: np.ndarray,
                    h: float, prefactor: float) -> np.ndarray:
    """L(y) for the Gaussian; `wall_poly` has shape (nb, y.size): b_j per evaluation point."""
    deg = max(poly.size, wall_poly.shape[0]) - 1
    T = _T(operator_code, y, h, deg)
    T0 = _T(operator_code, np.zeros(1), h, deg)[:, 0]
    sign = (-1.0) ** np.arange(deg + 1)
    N = sign[:, None] * T
    m = (1.0 + sign) * T0
    P = m[:, None] - N
    a = taylor_coefficients(poly, y)
    acc = a[0] * N[0]                                  # f(y) N_0
    for k in range(1, a.shape[0]):
        acc -= a[k] * P[k]
    for j in range(wall_poly.shape[0]):
        for i in range(j + 1):
            acc -= wall_poly[j] * math.comb(j, i) * y ** (j - i) * N[i]
    return prefactor * acc
