"""Gaussian kernels: untruncated, and truncated at q = 3 (the paper's kernel)."""
import math

from .._jit import njit
from ._base import Kernel
from ._fastexp import fast_exp

__all__ = ["Gaussian", "Gaussian3"]

_E9 = math.exp(-9.0)


@njit(error_model="numpy")
def gaussian_w(q):
    return fast_exp(-q * q)


@njit(error_model="numpy")
def gaussian_dw(q):
    return -2.0 * q * fast_exp(-q * q)


@njit(error_model="numpy")
def gaussian_dw_over_q_sq(q2):
    """w'(q)/q = -2 e^{-q^2} of the Gaussian as a function of q^2 (for loops that have r^2, not r).

    Uses the vectorisable ``fast_exp`` (within 1 ulp of exp), so that a loop of
    calls compiles to vector code. Also the Gaussian3's w'(q)/q for q^2 < 9.
    """
    return -2.0 * fast_exp(-q2)


@njit(error_model="numpy")
def gaussian_dw_over_q(q):
    return gaussian_dw_over_q_sq(q * q)


@njit(error_model="numpy")
def gaussian3_w(q):
    return fast_exp(-q * q) - _E9 if q < 3.0 else 0.0


@njit(error_model="numpy")
def gaussian3_dw(q):
    return -2.0 * q * fast_exp(-q * q) if q < 3.0 else 0.0


@njit(error_model="numpy")
def gaussian3_dw_over_q(q):
    return gaussian_dw_over_q_sq(q * q) if q < 3.0 else 0.0


class Gaussian(Kernel):
    r"""Gaussian kernel :math:`w = e^{-q^2}`, unbounded support.

    :math:`\sigma_1 = 1/\sqrt\pi`, :math:`\sigma_2 = 1/\pi`, :math:`\sigma_3 = \pi^{-3/2}`.
    """

    id = "gaussian"
    label = "Gaussian"
    support = math.inf
    breakpoints = ()
    sigma = {1: 1.0 / math.sqrt(math.pi), 2: 1.0 / math.pi, 3: math.pi ** -1.5}
    code = 0
    _w, _dw, _dw_over_q = staticmethod(gaussian_w), staticmethod(gaussian_dw), staticmethod(gaussian_dw_over_q)
    quadrature_radius = 9.0          # e^{-81} q^7 < 1e-28
    quadrature_breaks = tuple(float(q) for q in range(1, 9))


class Gaussian3(Kernel):
    r"""Gaussian truncated and shifted to vanish at q = 3 (Souto-Iglesias et al.).

    :math:`w = e^{-q^2} - e^{-9}` for q < 3. Its derivative jumps at q = 3.
    Normalisation (the integrals of :math:`w\,q^{d-1}` over [0, 3]):

    .. math:: \sigma_1 = \frac{1}{\sqrt\pi\,\mathrm{erf}\,3 - 6e^{-9}}, \quad
              \sigma_2 = \frac{1}{\pi(1 - 10e^{-9})}, \quad
              \sigma_3 = \frac{1}{\pi^{3/2}\mathrm{erf}\,3 - 42\pi e^{-9}}.
    """

    id = "gaussian3"
    label = "Gaussian cut at 3h"
    support = 3.0
    breakpoints = ()
    sigma = {
        1: 1.0 / (math.sqrt(math.pi) * math.erf(3.0) - 6.0 * _E9),
        2: 1.0 / (math.pi * (1.0 - 10.0 * _E9)),
        3: 1.0 / (math.pi**1.5 * math.erf(3.0) - 42.0 * math.pi * _E9),
    }
    code = 1
    _w, _dw, _dw_over_q = staticmethod(gaussian3_w), staticmethod(gaussian3_dw), staticmethod(gaussian3_dw_over_q)
    quadrature_breaks = (1.0, 2.0)   # splits for accuracy; w is one smooth piece
