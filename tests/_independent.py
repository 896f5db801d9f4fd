"""Independent values shared by several test files (computed here from first principles, not by sphverify).

- :data:`U0M_LINEAR_WALL_VALUE`: closed forms of the GP-U0M wall value h L(0) of the linear
  field, MVT, :math:`(4\\sigma_2/h)\\int_0^R w\\,dq` worked out by hand per kernel (README table).
- :func:`bulk_symbol_bound`: the von Neumann bound of the explicit step on the infinite
  lattice from the kernel's own f(r), without any solver code (:func:`lattice_weights`: its
  pair weights).
"""
import itertools
import math

import numpy as np

from sphverify.kernels import KERNELS

U0M_LINEAR_WALL_VALUE = {
    "gaussian": 2 / math.sqrt(math.pi),
    "gaussian3": 4 * (math.sqrt(math.pi) * math.erf(3) / 2 - 3 * math.exp(-9)) / (math.pi * (1 - 10 * math.exp(-9))),
    "wendland-c2": 14 / (3 * math.pi),
    "wendland-c4": 16 / (3 * math.pi),
    "cubic-spline": 30 / (7 * math.pi),
    "quintic-spline": 840 / (239 * math.pi),
}


def lattice_weights(op, kernel_id, ratio):
    """(m, n, cw) of the infinite lattice at h = 1, dx = `ratio`: the offsets (m, n) != 0 within the
    support and c w(m dx, n dx), w = (1/r) dW/dr (times e_x^2 for MCGVT), c = 2 (MVT) or 8 (MCGVT).
    """
    k = KERNELS.resolve(kernel_id)
    h, dx = 1.0, ratio
    M = int(k.support / ratio) + 1
    m, n = np.meshgrid(np.arange(-M, M + 1), np.arange(-M, M + 1), indexing="ij")
    m, n = m.ravel(), n.ravel()
    r = np.hypot(m * dx, n * dx)
    keep = (m * m + n * n > 0) & (r < k.support * h * (1 - 1e-10))
    m, n, r = m[keep], n[keep], r[keep]
    w = k.dwds_over_s(r, h) * (1.0 if op == "mvt" else (m * dx) ** 2 / r**2)
    return m, n, (2.0 if op == "mvt" else 8.0) * w


def bulk_symbol_bound(op, kernel_id, ratio, kx_only=None, n_k=121):
    """2 / (h^2 max |lambda(k)|) on the infinite lattice, on an n_k x n_k grid of [0, pi/dx]^2.

    lambda(k) = c V sum_{(m,n) != 0} w(m dx, n dx) (1 - cos(kx m dx + ky n dx)), w = (1/r) dW/dr
    (times e_x^2 for MCGVT); `kx_only` fixes kx (0: row modes).
    """
    dx = ratio
    m, n, cw = lattice_weights(op, kernel_id, ratio)
    kk = np.linspace(0, np.pi / dx, n_k)
    kxs = kk if kx_only is None else [kx_only]
    lam = max(abs(dx * dx * np.sum(cw * (1 - np.cos(kx * m * dx + ky * n * dx))))
              for kx, ky in itertools.product(kxs, kk))
    return 2.0 / lam
