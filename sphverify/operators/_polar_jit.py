"""Compiled polar-coordinate quadrature of the continuous SPH Laplacian (any kernel).

About the evaluation point (0, y): x' = s cos(theta), y' = y + s sin(theta).
The disk s < y lies in the fluid; for s > y the circle crosses the wall at
sin(theta) = -y/s. There the variable t = sqrt(s^2 - y^2) removes the
square-root endpoint of the arc angles (cos(theta0) = t/s), and the t-range is
graded geometrically from t = y upwards because the integrand in t has a
branch point at t = +-iy, close to the real axis when y << h.
Radial pieces are also split at every kernel breakpoint circle.
"""
import math

import numpy as np
from .._jit import njit
from ..fields import _jit as fj
from ..kernels._jit import shape_derivative_over_q
from ..walls import _jit as wj
from . import _jit as oj

#: Ratio of consecutive piece ends of the graded t-pieces next to t = 0 (:func:`graded_edges`).
GRADE = 4.0


@njit(error_model="numpy")
def graded_edges(a, T, breaks, unit):
    """Sorted ends of the t-pieces on (0, T], t = sqrt(s^2 - a^2): T, each breakpoint circle, a graded start.

    A breakpoint radius ``breaks[i] * unit`` > a ends a piece at its t; from t = a the ends grow by
    GRADE (a, GRADE a, ... < T), because the integrand in t has a branch point (or a pole) at
    t = +-i a, close to the real axis when a is small. Shared by the polar quadrature and
    ``takeda_kappa``.
    """
    edges = [T]
    for ib in range(breaks.size):
        b = breaks[ib] * unit
        if b > a:
            edges.append(math.sqrt((b - a) * (b + a)))
    if a > 0.0:
        g = a
        while g < T:
            edges.append(g)
            g *= GRADE
    return np.sort(np.array(edges))


@njit(error_model="numpy")
def _arc(operator_code, wall_code, poly, amp, wav, phase, y, s, Uw, m, lo, hi, xa, wa, wall_side):
    half = 0.5 * (hi - lo)
    if half <= 0.0:
        return 0.0
    mid = 0.5 * (hi + lo)
    acc = 0.0
    for k in range(xa.size):
        th = mid + half * xa[k]
        yp = y + s * math.sin(th)
        if wall_side:
            # a node may round to yp >= 0 on an arc that ends at the wall
            dev = wj.deficit(wall_code, poly, amp, wav, phase, y, min(yp, 0.0), Uw, m)
        else:
            dev = fj.difference(poly, amp, wav, phase, y, yp)
        acc += wa[k] * dev * oj.direction_weight(operator_code, math.cos(th))
    return acc * half


@njit(error_model="numpy")
def polar_point(y, h, kernel, operator_code, walls, field, radial, angular):
    """Integral of (f(y) - u~) g(e) w'(q)/q over the plane, before the factor c sigma / h^4.

    `kernel` is the ``_records.KernelQuadrature``, `walls` the ``WallModel``, `field` the
    ``fields.FieldParts``, `radial` and `angular` the Gauss-Legendre (nodes, weights) in s (or t)
    and in the angle.
    """
    record, radius_q, breaks_q = kernel.record, kernel.radius_q, kernel.breaks_q
    wall_code, Uw = walls.wall_code, walls.Uw
    poly, amp, wav, phase = field.poly, field.amp, field.wav, field.phase
    xr, wr = radial
    xa, wa = angular
    m = wj.takeda_slope(poly, amp, wav, phase, y, Uw) if wall_code == wj.TAKEDA else 0.0
    R = radius_q * h
    hp = 0.5 * math.pi
    total = 0.0
    # disk s < min(y, R): whole circles in the fluid
    smax = min(y, R)
    nb = breaks_q.size
    a = 0.0
    for ib in range(nb + 1):
        b = breaks_q[ib] * h if ib < nb else smax
        b = min(b, smax)
        if b > a:
            for i in range(xr.size):
                s = a + 0.5 * (b - a) * (xr[i] + 1.0)
                phi = _arc(operator_code, wall_code, poly, amp, wav, phase, y, s, Uw, m,
                           -hp, hp, xa, wa, False)
                total += 0.5 * (b - a) * wr[i] * s * shape_derivative_over_q(record, s / h) * phi
            a = b
    if y >= R:
        return total
    # annulus y < s < R in t = sqrt(s^2 - y^2)
    T = math.sqrt(R * R - y * y)
    e = graded_edges(y, T, breaks_q, h)
    a = 0.0
    for ie in range(e.size):
        b = e[ie]
        if b > a:
            for i in range(xr.size):
                t = a + 0.5 * (b - a) * (xr[i] + 1.0)
                s = math.sqrt(y * y + t * t)
                th0 = math.atan2(y, t)
                phi = _arc(operator_code, wall_code, poly, amp, wav, phase, y, s, Uw, m,
                           -hp, -th0, xa, wa, True)
                phi += _arc(operator_code, wall_code, poly, amp, wav, phase, y, s, Uw, m,
                            -th0, hp, xa, wa, False)
                # s ds = t dt
                total += 0.5 * (b - a) * wr[i] * t * shape_derivative_over_q(record, s / h) * phi
            a = b
    return total


@njit(error_model="numpy")
def polar_profile(ys, h, kernel, operator_code, walls, field, radial, angular, scale, out):
    """``out[i] = scale * polar_point(ys[i], ...)`` for every height (arguments as :func:`polar_point`)."""
    for i in range(ys.size):
        out[i] = scale * polar_point(ys[i], h, kernel, operator_code, walls, field, radial, angular)
