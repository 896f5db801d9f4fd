"""Wendland kernels psi_{3,1} (C2) and psi_{3,2} (C4), support 2h."""
import math

from .._jit import njit
from ._base import Kernel

__all__ = ["WendlandC2", "WendlandC4"]


@njit(error_model="numpy")
def wendland_c2_w(q):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return a**4 * (2.0 * q + 1.0)


@njit(error_model="numpy")
def wendland_c2_dw_over_q(q):
    # w' = -5 q (1 - q/2)^3
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return -5.0 * a**3


@njit(error_model="numpy")
def wendland_c2_dw(q):
    return q * wendland_c2_dw_over_q(q)


@njit(error_model="numpy")
def wendland_c4_w(q):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return a**6 * (8.75 * q * q + 9.0 * q + 3.0)


@njit(error_model="numpy")
def wendland_c4_dw_over_q(q):
    # w' = -7 q (1 - q/2)^5 (5 q + 2)
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return -7.0 * a**5 * (5.0 * q + 2.0)


@njit(error_model="numpy")
def wendland_c4_dw(q):
    return q * wendland_c4_dw_over_q(q)


class WendlandC2(Kernel):
    r"""Wendland :math:`\psi_{3,1}`: :math:`w = (1 - q/2)^4 (2q + 1)`, q < 2.

    The same function in 1–3 D: :math:`\sigma_1 = 3/4`, :math:`\sigma_2 = 7/(4\pi)`,
    :math:`\sigma_3 = 21/(16\pi)`. :math:`w'(q) = -5q(1 - q/2)^3`.
    """

    id = "wendland-c2"
    label = "Wendland C2"
    support = 2.0
    breakpoints = ()
    sigma = {1: 0.75, 2: 7.0 / (4.0 * math.pi), 3: 21.0 / (16.0 * math.pi)}
    code = 2
    _w, _dw, _dw_over_q = staticmethod(wendland_c2_w), staticmethod(wendland_c2_dw), staticmethod(wendland_c2_dw_over_q)


class WendlandC4(Kernel):
    r"""Wendland :math:`\psi_{3,2}`: :math:`w = (1 - q/2)^6 (35q^2/4 + 9q + 3)`, q < 2.

    :math:`\sigma_1 = 9/32`, :math:`\sigma_2 = 3/(4\pi)`, :math:`\sigma_3 = 165/(256\pi)`.
    :math:`w'(q) = -7q(1 - q/2)^5 (5q + 2)`.
    """

    id = "wendland-c4"
    label = "Wendland C4"
    support = 2.0
    breakpoints = ()
    sigma = {1: 9.0 / 32.0, 2: 3.0 / (4.0 * math.pi), 3: 165.0 / (256.0 * math.pi)}
    code = 3
    _w, _dw, _dw_over_q = staticmethod(wendland_c4_w), staticmethod(wendland_c4_dw), staticmethod(wendland_c4_dw_over_q)
