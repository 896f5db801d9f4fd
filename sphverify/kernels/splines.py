"""Schoenberg B-spline kernels M4 (cubic, support 2h) and M6 (quintic, support 3h)."""
import math

from .._jit import njit
from ._base import Kernel

__all__ = ["CubicSpline", "QuinticSpline"]


@njit(error_model="numpy")
def cubic_w(q):
    if q < 1.0:
        return 1.0 - 1.5 * q * q + 0.75 * q * q * q
    if q < 2.0:
        a = 2.0 - q
        return 0.25 * a * a * a
    return 0.0


@njit(error_model="numpy")
def cubic_dw(q):
    if q < 1.0:
        return q * (-3.0 + 2.25 * q)
    if q < 2.0:
        a = 2.0 - q
        return -0.75 * a * a
    return 0.0


@njit(error_model="numpy")
def cubic_dw_over_q(q):
    if q < 1.0:
        return -3.0 + 2.25 * q
    if q < 2.0:
        a = 2.0 - q
        return -0.75 * a * a / q
    return 0.0


@njit(error_model="numpy")
def quintic_w(q):
    if q >= 3.0:
        return 0.0
    a = 3.0 - q
    out = a**5
    if q < 2.0:
        out -= 6.0 * (2.0 - q) ** 5
    if q < 1.0:
        out += 15.0 * (1.0 - q) ** 5
    return out


@njit(error_model="numpy")
def quintic_dw(q):
    if q < 1.0:  # the three powers cancel to O(q) near 0: use the divided form
        return q * (-120.0 + q * q * (120.0 - 50.0 * q))
    if q >= 3.0:
        return 0.0
    out = -5.0 * (3.0 - q) ** 4
    if q < 2.0:
        out += 30.0 * (2.0 - q) ** 4
    return out


@njit(error_model="numpy")
def quintic_dw_over_q(q):
    # inner piece divided by q analytically, so the value at q = 0 is exact
    if q < 1.0:
        return -120.0 + q * q * (120.0 - 50.0 * q)
    return quintic_dw(q) / q


class CubicSpline(Kernel):
    r"""Cubic B-spline M4: :math:`w = 1 - \tfrac32 q^2 + \tfrac34 q^3` (q < 1),
    :math:`\tfrac14 (2 - q)^3` (1 <= q < 2).

    :math:`\sigma_1 = 2/3`, :math:`\sigma_2 = 10/(7\pi)`, :math:`\sigma_3 = 1/\pi`.
    """

    id = "cubic-spline"
    label = "cubic spline"
    support = 2.0
    breakpoints = (1.0,)
    sigma = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}
    code = 4
    _w, _dw, _dw_over_q = staticmethod(cubic_w), staticmethod(cubic_dw), staticmethod(cubic_dw_over_q)


class QuinticSpline(Kernel):
    r"""Quintic B-spline M6: :math:`w = (3-q)_+^5 - 6(2-q)_+^5 + 15(1-q)_+^5`.

    :math:`\sigma_1 = 1/120`, :math:`\sigma_2 = 7/(478\pi)`, :math:`\sigma_3 = 1/(120\pi)`.
    """

    id = "quintic-spline"
    label = "quintic spline"
    support = 3.0
    breakpoints = (1.0, 2.0)
    sigma = {1: 1.0 / 120.0, 2: 7.0 / (478.0 * math.pi), 3: 1.0 / (120.0 * math.pi)}
    code = 5
    _w, _dw, _dw_over_q = staticmethod(quintic_w), staticmethod(quintic_dw), staticmethod(quintic_dw_over_q)
