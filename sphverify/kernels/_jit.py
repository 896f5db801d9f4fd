"""Compiled helpers shared by all kernels (no formulas here)."""
import numpy as np
from numba import njit


@njit(error_model="numpy")
def map_scalar(fn, q):
    out = np.empty(q.size)
    for i in range(q.size):
        out[i] = fn(q[i])
    return out


def _dispatch():
    """Build ``dw_q(code, q)``: w'(q)/q of the kernel with private ``code``.

    Compiled loops that take a kernel by code call this; the formulas stay in
    the kernel modules.
    """
    from .gaussian import gaussian_dw_q, gaussian3_dw_q
    from .splines import cubic_dw_q, quintic_dw_q
    from .wendland import wendland_c2_dw_q, wendland_c4_dw_q

    @njit(error_model="numpy")
    def dw_q(code, q):
        if code == 0:
            return gaussian_dw_q(q)
        if code == 1:
            return gaussian3_dw_q(q)
        if code == 2:
            return wendland_c2_dw_q(q)
        if code == 3:
            return wendland_c4_dw_q(q)
        if code == 4:
            return cubic_dw_q(q)
        return quintic_dw_q(q)

    return dw_q


dw_q = _dispatch()


def _dispatch_w():
    """Build ``w_q(code, q)``: the shape function w(q) of the kernel with private ``code``."""
    from .gaussian import gaussian3_w, gaussian_w
    from .splines import cubic_w, quintic_w
    from .wendland import wendland_c2_w, wendland_c4_w

    @njit(error_model="numpy")
    def w_q(code, q):
        if code == 0:
            return gaussian_w(q)
        if code == 1:
            return gaussian3_w(q)
        if code == 2:
            return wendland_c2_w(q)
        if code == 3:
            return wendland_c4_w(q)
        if code == 4:
            return cubic_w(q)
        return quintic_w(q)

    return w_q


w_q = _dispatch_w()
