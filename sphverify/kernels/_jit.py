"""Compiled helpers shared by all kernels (no formulas here): maps and the dispatch on a ``KernelRecord``.

``shape(kernel, q)`` is w(q), ``shape_derivative(kernel, q)`` is w'(q) and
``shape_derivative_over_q(kernel, q)`` is w'(q)/q of the kernel whose
``_records.KernelRecord`` is `kernel` (the names of the ``Kernel`` methods). The built-in
kernels (codes 0..5) call their own compiled formulas, in the kernel modules; a tabulated
kernel (code ``TABULATED``) evaluates its piecewise Chebyshev tables (:func:`tabulated`).
Every record has one numba type: one compiled copy serves every kernel.

The dispatchers, the table lookups, ``solver._viscous_jit.pair_weight`` and the candidate
loops of the halved particle loop are inlined at
numba's IR level (``inline="always"``): a call that takes the record (which holds arrays)
increfs and decrefs every array on each call, which made the built-in kernels' scalar pair
loops several times slower; inlined, numba's reference-count pruning removes those pairs and
the built-in kernels run as fast as with an integer code (one particle-solver evaluation at
h = 0.02, minimum of ~300 runs, this code / the integer code, run side by side under the
same load: 0.99-1.03 for gaussian3, <= 1 for wendland-c2 and quintic-spline; without the
inlined candidate loops gaussian3 was 1.2x slower).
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


@njit(error_model="numpy", inline="always")
def tabulated(kernel, table, q):
    """The piecewise Chebyshev series of `table` (one of the record's tables) at q; 0 for q >= support.

    The segment is found by a scan of the (few) breakpoints, the panel by one division
    (uniform panels within a segment), the series summed by Clenshaw's recurrence. NaN gives NaN.
    """
    if q >= kernel.support:
        return 0.0
    if q != q:
        return q
    edges = kernel.edges
    s = 0
    while s + 2 < edges.size and q >= edges[s + 1]:
        s += 1
    x = (q - edges[s]) * kernel.inv_width[s]
    k = min(max(int(x), 0), kernel.count[s] - 1)
    t = 2.0 * (x - k) - 1.0
    row = kernel.first[s] + k
    n = table.shape[1]
    b1 = 0.0
    b2 = 0.0
    for j in range(n - 1, 0, -1):
        b0 = table[row, j] + 2.0 * t * b1 - b2
        b2 = b1
        b1 = b0
    return table[row, 0] + t * b1 - b2


def _by_code(attr, table):
    """A compiled ``fn(kernel, q)``: the kernel class attribute `attr` of the built-in code, else `table`."""
    f0, f1, f2, f3, f4, f5 = (getattr(cls, attr) for cls in _IN_CODE_ORDER)

    @njit(error_model="numpy", inline="always")
    def by_code(kernel, q):
        code = kernel.code
        if code == 0:
            return f0(q)
        if code == 1:
            return f1(q)
        if code == 2:
            return f2(q)
        if code == 3:
            return f3(q)
        if code == 4:
            return f4(q)
        if code == 5:
            return f5(q)
        return table(kernel, q)

    return by_code


@njit(error_model="numpy", inline="always")
def _table_w(kernel, q):
    return tabulated(kernel, kernel.w, q)


@njit(error_model="numpy", inline="always")
def _table_dw(kernel, q):
    return tabulated(kernel, kernel.dw, q)


@njit(error_model="numpy", inline="always")
def _table_dw_over_q(kernel, q):
    return tabulated(kernel, kernel.dw_over_q, q)


#: w(q) of the kernel of record `kernel`: ``shape(kernel, q)``.
shape = _by_code("_w", _table_w)
#: w'(q) of the kernel of record `kernel`.
shape_derivative = _by_code("_dw", _table_dw)
#: w'(q)/q (finite at q = 0) of the kernel of record `kernel`.
shape_derivative_over_q = _by_code("_dw_over_q", _table_dw_over_q)


def _mapped(fn):
    """A compiled ``map(kernel, q)``: ``fn(kernel, q[i])`` over the 1-D float array `q` (a new array).

    One compiled map per shape function, not one taking the function as an argument: numba
    re-dispatches a call with a compiled-function argument on every call (milliseconds each).
    """
    @njit(error_model="numpy")
    def mapped(kernel, q):
        out = np.empty(q.size)
        for i in range(q.size):
            out[i] = fn(kernel, q[i])
        return out

    return mapped


#: ``MAPS[name](kernel, q)``: :data:`shape`, :data:`shape_derivative` or :data:`shape_derivative_over_q`
#: of the record `kernel` at every element of `q`.
MAPS = {"shape": _mapped(shape), "shape_derivative": _mapped(shape_derivative),
        "shape_derivative_over_q": _mapped(shape_derivative_over_q)}
