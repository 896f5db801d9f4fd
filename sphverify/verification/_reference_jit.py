r"""Compiled reference operators on the particles of an :class:`OperatorCase`.

For a target fluid particle a, sources b (fluid particles, and the wall model's sources)
of volume V_b,

.. math:: (L u)_a = c \sum_b V_b\,(u_a - \tilde u_b)\, w_{ab},

with w_ab the one pair weight ``solver._viscous_jit.pair_weight`` (g(e) (1/r) dW/dr
r^2/(r^2 + eta2)) and the velocity of a wall source from the one mirror rule
``walls._jit.mirror_rule``:

- ``gp-asm`` / ``gp-u0m`` / ``takeda``: a source at the mirror image (x_b, -y_b) of every
  fluid particle b, at depth d = y_b, volume V_b, seen with 2Uw - u_b / Uw /
  Uw - (y_b / y_a)(u_a - Uw);
- ``ffp``: the case's fixed wall particles, seen with Uw;
- ``truncated``: no wall source at all.

A pair counts when r^2 < ``r2_cut`` (the solver's ``r2_open``, or just beyond the support
for the edge-pair variant), and its weight is taken at min(r^2, ``r2_max``). With a
period P > 0 the x-separation is the minimum image. Fluid arrays come sorted by y
(``order``, ``ys``) so that each target scans only the rows within reach.
"""
import math

import numpy as np
from numba import njit

from ..solver._viscous_jit import pair_weight
from ..walls._jit import FFP, GP_ASM, GP_U0M, TAKEDA, mirror_rule

#: The wall code of the signature without any wall source.
TRUNCATED = -1


@njit(error_model="numpy")
def _min_image(dxp, period):
    if period > 0.0:
        dxp -= period * math.floor(dxp / period + 0.5)
    return dxp


@njit(error_model="numpy")
def laplacian_at(targets, fx, fy, fu, fvol, order, ys, wx, wy, wvol, period, wall_code, kcode, ocode, h, fscale,
                 c, eta2, r2_cut, r2_max, radius, Uw, out):
    """out[t] = (L u) at fluid particle targets[t] (see the module docstring). Returns nothing."""
    window = radius * (1.0 + 1e-9)
    mirror = wall_code == GP_ASM or wall_code == GP_U0M or wall_code == TAKEDA
    for t in range(targets.size):
        a = targets[t]
        xa = fx[a]
        ya = fy[a]
        ua = fu[a]
        acc = 0.0
        lo = np.searchsorted(ys, ya - window)
        hi = np.searchsorted(ys, ya + window, side="right")
        for s in range(lo, hi):
            b = order[s]
            if b == a:
                continue
            dxp = _min_image(xa - fx[b], period)
            dyp = ya - fy[b]
            r2 = dxp * dxp + dyp * dyp
            if r2 < r2_cut:
                acc += fvol[b] * pair_weight(kcode, ocode, dxp, min(r2, r2_max), h, fscale, eta2) * (ua - fu[b])
        if mirror:
            m = (ua - Uw) / ya if wall_code == TAKEDA else 0.0
            hi = np.searchsorted(ys, window - ya, side="right")
            for s in range(hi):
                b = order[s]
                dxp = _min_image(xa - fx[b], period)
                dyp = ya + fy[b]
                r2 = dxp * dxp + dyp * dyp
                if r2 < r2_cut:
                    ub = mirror_rule(wall_code, fu[b], fy[b], Uw, m)
                    acc += fvol[b] * pair_weight(kcode, ocode, dxp, min(r2, r2_max), h, fscale, eta2) * (ua - ub)
        elif wall_code == FFP:
            for b in range(wx.size):
                dxp = _min_image(xa - wx[b], period)
                dyp = ya - wy[b]
                r2 = dxp * dxp + dyp * dyp
                if r2 < r2_cut:
                    ub = mirror_rule(wall_code, Uw, -wy[b], Uw, 0.0)
                    acc += wvol[b] * pair_weight(kcode, ocode, dxp, min(r2, r2_max), h, fscale, eta2) * (ua - ub)
        out[t] = c * acc
