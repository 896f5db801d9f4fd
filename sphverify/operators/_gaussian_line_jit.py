"""Compiled line quadrature of the continuous Laplacian for the untruncated Gaussian.

With W = e^{-s^2/h^2}/(pi h^2) the x'-integral is analytic (the Gaussian
separates), leaving L(y) = c * integral of (f(y) - u~(y')) A(y' - y) dy':

.. math:: A_{mvt}(\\eta) = \\int \\frac{1}{s}\\frac{dW}{ds} dx' = -\\frac{2}{\\sqrt\\pi h^3} e^{-\\eta^2/h^2},

.. math:: A_{mcgvt}(\\eta) = \\int \\frac{x'^2}{s^2}\\frac{1}{s}\\frac{dW}{ds} dx'
          = -\\frac{2}{\\pi h^4}\\left(\\sqrt\\pi\\, h\\, e^{-\\eta^2/h^2}
            - \\pi |\\eta|\\,\\mathrm{erfc}(|\\eta|/h)\\right),

using :math:`\\int x^2/(x^2+a^2) e^{-x^2/h^2} dx = \\sqrt\\pi h - \\pi|a| e^{a^2/h^2}\\mathrm{erfc}(|a|/h)`
(the product e^{-a^2/h^2} e^{a^2/h^2} is cancelled analytically, so nothing overflows).
The y'-integral is split at the wall, at eta = 0 (the kink of |eta|) and into
pieces of width h, each done by Gauss-Legendre; it is truncated at |eta| = cut * h
(the caller picks cut from the tolerance; points with y >= cut * h get no wall work).
"""
import math

from .._jit import njit
from ..fields import _jit as fj
from ..walls import _jit as wj
from . import _jit as oj

_SQRT_PI = math.sqrt(math.pi)


@njit(error_model="numpy")
def line_weight(operator_code, eta, h):
    """A(eta) of the operator for the Gaussian, in 2D."""
    q = abs(eta) / h
    if operator_code == oj.MVT:
        return -2.0 / (_SQRT_PI * h**3) * math.exp(-q * q)
    return -2.0 / (math.pi * h**4) * (_SQRT_PI * h * math.exp(-q * q) - math.pi * abs(eta) * math.erfc(q))


@njit(error_model="numpy")
def _segment(operator_code, wall_code, poly, amp, wav, phase, y, h, Uw, m, ext, lo, hi, xr, wr, wall_side):
    """Integral over eta in [lo, hi], split into pieces of width <= h."""
    if hi <= lo:
        return 0.0
    n = max(1, int(math.ceil((hi - lo) / h - 1e-12)))
    width = (hi - lo) / n
    acc = 0.0
    for p in range(n):
        a = lo + p * width
        for i in range(xr.size):
            eta = a + 0.5 * width * (xr[i] + 1.0)
            yp = y + eta
            if wall_side:
                dev = wj.deficit(wall_code, poly, amp, wav, phase, y, min(yp, 0.0), Uw, m, ext)
            else:
                dev = fj.difference(poly, amp, wav, phase, y, yp)
            acc += 0.5 * width * wr[i] * dev * line_weight(operator_code, eta, h)
    return acc


@njit(error_model="numpy")
def line_profile(ys, h, cut_q, operator_code, walls, field, nodes, out):
    """L(y) at every height ``ys`` (``out``), the y'-integral truncated at ``cut_q * h``.

    `walls` is the ``_records.WallModel``, `field` the ``fields.FieldParts``, `nodes` the
    Gauss-Legendre (nodes, weights) of each piece.
    """
    wall_code, Uw = walls.wall_code, walls.Uw
    poly, amp, wav, phase = field.poly, field.amp, field.wav, field.phase
    xr, wr = nodes
    cut = cut_q * h
    for j in range(ys.size):
        y = ys[j]
        m = wj.point_term(wall_code, poly, amp, wav, phase, y, Uw)
        ext = wj.at_height(walls.ext, y)
        acc = _segment(operator_code, wall_code, poly, amp, wav, phase, y, h, Uw, m, ext,
                       max(-y, -cut), 0.0, xr, wr, False)
        acc += _segment(operator_code, wall_code, poly, amp, wav, phase, y, h, Uw, m, ext,
                        0.0, cut, xr, wr, False)
        if y < cut:
            lines = wj.extension_lines(wall_code, ext, y, cut)
            lo = -cut
            for i in range(lines.size):     # split where the extension is not smooth (eta = -y - depth)
                acc += _segment(operator_code, wall_code, poly, amp, wav, phase, y, h, Uw, m, ext,
                                lo, -y - lines[i], xr, wr, True)
                lo = -y - lines[i]
            acc += _segment(operator_code, wall_code, poly, amp, wav, phase, y, h, Uw, m, ext,
                            lo, -y, xr, wr, True)
        out[j] = oj.prefactor(operator_code, 2) * acc
