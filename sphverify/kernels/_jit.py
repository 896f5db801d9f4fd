"""Compiled helpers shared by all kernels (no formulas here): a map and the dispatch on ``kernel_code``.

``shape(kernel_code, q)`` is w(q) and ``shape_derivative_over_q(kernel_code, q)`` is w'(q)/q of
the kernel whose private ``code`` is `kernel_code` (the names of the ``Kernel`` methods);
compiled loops that take a kernel by code call these, the formulas stay in the kernel modules.
"""
import numpy as np
from .._jit import njit
from .gaussian import Gaussian, Gaussian3
from .splines import CubicSpline, QuinticSpline
from .wendland import WendlandC2, WendlandC4

_IN_CODE_ORDER = sorted((Gaussian, Gaussian3, WendlandC2, WendlandC4, CubicSpline, QuinticSpline),
                        key=lambda cls: cls.code)
if [cls.code for cls in _IN_CODE_ORDER] != list(range(6)):  # the dispatch below relies on these codes
    raise RuntimeError(f"kernel codes must be 0..5, got {[cls.code for cls in _IN_CODE_ORDER]}")


@njit(error_model="numpy")
def map_scalar(fn, q):
    """``fn(q[i])`` for every element of the 1-D float array `q` (a new array)."""
    out = np.empty(q.size)
    for i in range(q.size):
        out[i] = fn(q[i])
    return out


def _by_code(attr):
    """A compiled ``fn(kernel_code, q)`` that calls the kernel class attribute `attr` of that code."""
    f0, f1, f2, f3, f4, f5 = (getattr(cls, attr) for cls in _IN_CODE_ORDER)

    @njit(error_model="numpy")
    def by_code(kernel_code, q):
        if kernel_code == 0:
            return f0(q)
        if kernel_code == 1:
            return f1(q)
        if kernel_code == 2:
            return f2(q)
        if kernel_code == 3:
            return f3(q)
        if kernel_code == 4:
            return f4(q)
        return f5(q)

    return by_code


#: w(q) of the kernel with private code ``kernel_code``: ``shape(kernel_code, q)``.
shape = _by_code("_w")
#: w'(q)/q (finite at q = 0) of the kernel with private code ``kernel_code``.
shape_derivative_over_q = _by_code("_dw_over_q")
