"""An independent, row-by-row numpy evaluation of the discrete operator on the UNSHEARED lattice.

Pairs are decided with exact integer arithmetic on the lattice offsets (m, n):
(m^2 + n^2) (dx/h)^2 < support^2 with dx/h a Fraction, so no rounding enters
the decision. Weights come from the kernel's public ``f`` = (1/r) dW/dr.
"""
from fractions import Fraction
import math

import numpy as np


def reference_rows(field, wall_id, op_id, kernel, h, ratio: Fraction, B, Uw=0.0, Uw_top=None, edge="open",
                   cutoff=None):
    """(L f) at each lattice row for fluid + wall sources; ``edge="closed"`` counts edge pairs
    with the weight just inside the support (what floating-point luck could do)."""
    dx = float(ratio) * h
    ny = int(round(B / dx))
    S = kernel.support if math.isfinite(kernel.support) else cutoff
    S2 = Fraction(S).limit_denominator(1000) ** 2
    M = int(math.floor(S / float(ratio))) + 1
    c = 2.0 if op_id == "mvt" else 8.0
    uw_top = field.value(B) if Uw_top is None else Uw_top
    y = (np.arange(ny) + 0.5) * dx
    f = field.value(y)
    out = np.zeros(ny)
    ms = np.arange(-M, M + 1)

    def weights(n):
        keep = np.array([(Fraction(int(m) ** 2 + n * n) * ratio**2 < S2) if edge == "open"
                         else (Fraction(int(m) ** 2 + n * n) * ratio**2 <= S2) for m in ms])
        keep &= ~((ms == 0) & (n == 0))
        r = np.hypot(ms * dx, n * dx)
        rr = np.where(keep, r, h)                  # placeholder where not kept
        if edge == "closed":
            rr = np.minimum(rr, S * h * (1 - 1e-14))
        w = kernel.dwds_over_s(rr, h) * (1.0 if op_id == "mvt" else (ms * dx) ** 2 / rr**2)
        return np.where(keep, w, 0.0)

    table = {n: weights(n) for n in range(0, 2 * ny + 1) if n <= M + 1}
    for a in range(ny):
        acc = 0.0
        for b in range(ny):
            n = abs(a - b)
            if n in table:
                acc += np.sum(table[n]) * (f[a] - f[b])
            for depth_rows, uw, da in ((a + b + 1, Uw, y[a]), (2 * ny - a - b - 1, uw_top, B - y[a])):
                if depth_rows not in table:
                    continue
                d_img = (b + 0.5) * dx if depth_rows == a + b + 1 else (B - y[b])
                if wall_id == "gp-asm":
                    ut = 2 * uw - f[b]
                elif wall_id == "takeda":
                    fa_wall = f[a]
                    ut = uw - d_img / da * (fa_wall - uw)
                else:                          # gp-u0m, ffp: the same rows on the unsheared lattice
                    ut = uw
                acc += np.sum(table[depth_rows]) * (f[a] - ut)
        out[a] = c * dx * dx * acc
    return y, out
