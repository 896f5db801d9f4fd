r"""Your own kernel: a radial shape w(q) tabulated once, usable wherever a built-in kernel is.

:func:`custom` turns a Python function w(q) (and optionally w'(q) and the normalisation)
into a :class:`CustomKernel`. Compiled code never calls the Python function: w, w' and
w'/q are tabulated at construction as piecewise Chebyshev series and every level
(continuous integrals, discrete sums, the solvers, ``verify_operator``) evaluates these
tables through one compiled path (``kernels._jit.tabulated``), compiled once for all
user kernels.

Tables. The radii ``0 < b_1 < ... < b_m < support`` of `breakpoints` split [0, support)
into segments; each segment is split into uniform panels (so that the panel of q is
found by one division) and on each panel w is interpolated at the 16 Chebyshev points
of the first kind (degree 15). Panels are halved, segment by segment, until the table
matches the user's w at off-node points (10 per panel, the panel ends included) within
``TOLERANCE`` = 1e-13 of max|w|; a segment that still misses it at panels 1/256 as
wide as the start (a kink or a jump that is not a breakpoint) is refused. With `dw`,
w' and w'/q = dw(q)/q are interpolated at the same nodes (which never include q = 0)
and checked the same way; `dw` is also checked to be the derivative of w.

Without `dw` the derivative is the exact derivative of each panel's interpolant of w
(the Chebyshev series differentiated term by term), and w'/q on the panel at q = 0 is
that derivative divided by q as a polynomial (exact division after removing w'(0), which
must vanish). Its accuracy is that of spectral differentiation (round-off in w's
coefficients, amplified by the degree squared over the panel width): w' to about 1e-11 of
max|w'|, w'/q to about 1e-11 of |w''(0)| beyond the first panel (q >= 0.25) and 1e-9 on it
(the division by q amplifies the error of w' near 0); tests/kernels/test_custom.py measures
it for the Wendland C2 and the Gaussian against their closed-form derivatives and against
finite differences. Give `dw` when you need w' and w'/q to 1e-13.

Normalisation. Without `norm`, :math:`\sigma_d = 1 / \int_{R^d} w(|x|)\,dx` with
:math:`\int_{R^d} w = c_d \int_0^{S} w(q)\,q^{d-1}\,dq`, :math:`c_1 = 2, c_2 = 2\pi,
c_3 = 4\pi`, by 20-point Gauss-Legendre on every panel (with the user's w).
"""
from __future__ import annotations

import math
from numbers import Real

import numpy as np

from .._validate import positive
from ..errors import InputError
from ._base import Kernel
from ._records import TABULATED, KernelRecord

__all__ = ["custom", "CustomKernel", "TOLERANCE"]

#: Relative accuracy (to max|w|, max|w'|, max|w'/q|) the tables must reach at off-node points.
TOLERANCE = 1e-13

_NODES = 16                  # Chebyshev points of the first kind per panel (degree 15)
_START_WIDTH = 0.25          # initial panel width, in units of h
_HALVINGS = 8                # a segment is refused at panels 2^-8 of the initial width
_DW_CHECK = 1e-7             # `dw` must agree with the derivative of the w table to this
_DW0 = 1e-9                  # |w'(0)| / max|w'| above this: w'(q)/q is not finite at q = 0
_T_NODES = np.cos(np.pi * (np.arange(_NODES) + 0.5) / _NODES)
_T_CHECK = np.array([-1.0 + 1e-12, -0.83, -0.61, -0.37, -0.11, 0.19, 0.43, 0.67, 0.89, 1.0 - 1e-12])
_CD = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}


def _cheb_matrix(t, n=_NODES):
    """T_k(t_i), shape (t.size, n), by the three-term recurrence (stable on [-1, 1])."""
    out = np.empty((t.size, n))
    out[:, 0] = 1.0
    out[:, 1] = t
    for k in range(2, n):
        out[:, k] = 2.0 * t * out[:, k - 1] - out[:, k - 2]
    return out


# values at the nodes -> coefficients (the discrete Chebyshev transform, cos(k theta_j) exactly at
# the nodes theta_j); coefficients -> values at the check points t
_TO_COEF = np.cos(np.outer(np.arange(_NODES), np.pi * (np.arange(_NODES) + 0.5) / _NODES)) * (2.0 / _NODES)
_TO_COEF[0] *= 0.5
_AT_NODES = _cheb_matrix(_T_NODES)
_AT_CHECK = _cheb_matrix(_T_CHECK)
_AT_MINUS_ONE = np.cos(np.pi * np.arange(_NODES))       # T_k(-1) = (-1)^k


def _call(fn, name, q):
    """The user's function `fn` at the float array `q` (vectorised if it can, else point by point)."""
    try:
        out = np.asarray(fn(q), dtype=float)
    except (TypeError, ValueError):       # a scalar function (``if q < 3``) fed an array
        out = None
    if out is None or out.shape != q.shape:
        out = np.array([float(fn(float(x))) for x in q.ravel()]).reshape(q.shape)
    bad = ~np.isfinite(out)
    if bad.any():
        i = np.flatnonzero(bad.ravel())[0]
        raise InputError(f"`{name}` must be finite on [0, support); `{name}`({q.ravel()[i]!r}) = "
                         f"{out.ravel()[i]!r}")
    return out


def _cheb_derivative(coef, width):
    """Coefficients (same shape) of d/dq of the series `coef` (rows: panels of `width`)."""
    n = coef.shape[1]
    d = np.zeros_like(coef)
    # c'_{k-1} = c'_{k+1} + 2 k c_k, c'_0 halved
    for k in range(n - 1, 0, -1):
        d[:, k - 1] = (d[:, k + 1] if k + 1 < n else 0.0) + 2.0 * k * coef[:, k]
    d[:, 0] *= 0.5
    return d * (2.0 / width)[:, None]


def _divide_by_t_plus_one(coef):
    """Coefficients of (p(t) - p(-1)) / (t + 1) for the series `coef` (one row), padded to its length."""
    c = coef.copy()
    c[0] -= c @ _AT_MINUS_ONE
    quo, _ = np.polynomial.chebyshev.chebdiv(c, [1.0, 1.0])
    out = np.zeros_like(coef)
    out[:quo.size] = quo
    return out


class _Segments:
    """Uniform panels on every segment [edges[s], edges[s + 1]) (counts ``n[s]``)."""

    def __init__(self, edges):
        self.edges = np.asarray(edges, dtype=float)
        lengths = np.diff(self.edges)
        self.n = np.maximum(1, np.ceil(lengths / _START_WIDTH - 1e-9)).astype(np.int64)
        self.n0 = self.n.copy()

    def panels(self):
        """(segment index, start, width) of every panel, in order."""
        seg = np.repeat(np.arange(self.n.size), self.n)
        width = (np.diff(self.edges) / self.n)[seg]
        k = np.arange(seg.size) - np.repeat(np.cumsum(self.n) - self.n, self.n)
        return seg, self.edges[seg] + k * width, width


def _points(a, width, t):
    """q at the points t of every panel: shape (panels, t.size)."""
    return a[:, None] + 0.5 * width[:, None] * (t[None, :] + 1.0)


class _Table:
    """The tables of w, w', w'/q of one user kernel (built and checked in ``__init__``)."""

    def __init__(self, w, dw, edges):
        self.w_fn, self.dw_fn = w, dw
        self.segments = _Segments(edges)
        for _ in range(_HALVINGS + 1):
            bad = self._build()
            if bad is None:
                return
            if (self.segments.n[bad[0]] >= self.segments.n0[bad[0]] * 2**_HALVINGS):
                self._refuse(*bad)
            self.segments.n[self._failing] *= 2
        self._refuse(*bad)

    def _build(self):
        seg, a, width = self.segments.panels()
        self.seg, self.a, self.width = seg, a, width
        qn = _points(a, width, _T_NODES)
        qc = _points(a, width, _T_CHECK)
        self.w = _call(self.w_fn, "w", qn) @ _TO_COEF.T
        wc = _call(self.w_fn, "w", qc)
        failing = np.zeros(self.segments.n.size, dtype=bool)
        worst = None
        worst = self._compare("w", self.w, wc, seg, failing, worst)
        derivative = _cheb_derivative(self.w, width)
        if self.dw_fn is not None:
            self.dw = _call(self.dw_fn, "dw", qn) @ _TO_COEF.T
            self.dw_over_q = (_call(self.dw_fn, "dw", qn) / qn) @ _TO_COEF.T
            dwc = _call(self.dw_fn, "dw", qc)
            worst = self._compare("dw", self.dw, dwc, seg, failing, worst)
            worst = self._compare("dw", self.dw_over_q, dwc / qc, seg, failing, worst)
            self._derivative_gap = (np.max(np.abs(derivative @ _AT_CHECK.T - dwc))
                                    / max(np.max(np.abs(dwc)), np.finfo(float).tiny))
        else:
            self.dw = derivative
            values = (derivative @ _AT_NODES.T) / qn
            dwq = values @ _TO_COEF.T
            for i in np.flatnonzero(a == 0.0):
                dwq[i] = _divide_by_t_plus_one(derivative[i]) * (2.0 / width[i])
            self.dw_over_q = dwq
            self._derivative_gap = 0.0
        self._failing = failing
        return worst if failing.any() else None

    def _compare(self, name, coef, exact, seg, failing, worst):
        """Marks in `failing` the segments where the series `coef` misses `exact` (check points)."""
        err = np.abs(coef @ _AT_CHECK.T - exact)
        scale = max(np.nanmax(np.abs(exact)), np.finfo(float).tiny)
        rel = np.nan_to_num(err / scale, nan=0.0)
        per_panel = rel.max(axis=1)
        over = per_panel > TOLERANCE
        if over.any():
            failing[np.unique(seg[over])] = True
            i = int(np.argmax(per_panel))
            j = int(np.argmax(rel[i]))
            q = float(self.a[i] + 0.5 * self.width[i] * (_T_CHECK[j] + 1.0))
            if worst is None or per_panel[i] > worst[2]:
                worst = (int(seg[i]), name, float(per_panel[i]), q)
        return worst

    def _refuse(self, s, name, err, q):
        lo, hi = self.segments.edges[s], self.segments.edges[s + 1]
        raise InputError(
            f"`{name}` cannot be tabulated to {TOLERANCE:g} between the radii {lo:g} and {hi:g} (`breakpoints` "
            f"and the support): relative error {err:.1e} near q = {q:.6g} with panels of {(hi - lo) / self.segments.n[s]:.3g}; "
            f"`{name}` must be smooth between `breakpoints`: declare every radius where it changes its piece "
            f"(a kink or a jump) in `breakpoints`")


def _normalisations(w, table):
    """sigma_d, d = 1, 2, 3, of the user's `w` by Gauss-Legendre (20 points) on every table panel."""
    x, wt = np.polynomial.legendre.leggauss(20)
    q = _points(table.a, table.width, x)
    wq = _call(w, "w", q) * (0.5 * table.width[:, None]) * wt[None, :]
    sigma = {}
    for d in (1, 2, 3):
        integral = _CD[d] * float(np.sum(wq * q ** (d - 1)))
        if not integral > 0.0:
            raise InputError(f"`w` cannot be normalised in {d}-D: its integral over R^{d} is {integral:.6g} "
                             f"(it must be > 0); give `norm` to set sigma_d yourself")
        sigma[d] = 1.0 / integral
    return sigma


def _norm(norm, w, table):
    if norm is None:
        return _normalisations(w, table)
    if isinstance(norm, Real) and not isinstance(norm, bool):
        norm = {2: norm}
    if not isinstance(norm, dict) or not norm:
        raise InputError(f"`norm` must be a number (sigma_2) or a dict {{dim: sigma_d}} with dims 1, 2, 3, "
                         f"got {norm!r}")
    out = {}
    for d, s in norm.items():
        if d not in _CD or isinstance(d, bool):
            raise InputError(f"`norm` dims must be 1, 2 or 3, got {d!r}")
        if isinstance(s, bool) or not isinstance(s, Real) or not (math.isfinite(s) and s > 0):
            raise InputError(f"`norm`[{d}] must be a finite number > 0, got {s!r}")
        out[int(d)] = float(s)
    return out


class CustomKernel(Kernel):
    r"""A user kernel: W(s, h) = sigma_d / h^d w(s / h), w given as a Python function, tabulated.

    Built by :func:`custom` (see there for the parameters). Private ``code`` 6 ("tabulated"):
    compiled code evaluates its tables (``record``), never the Python function. The Python
    methods (``shape``, ``shape_derivative``, ``shape_derivative_over_q``, ``w``, ``dwds``,
    ``dwds_over_s``) evaluate the same tables, so every level sees the same function.
    """

    code = TABULATED

    def __init__(self, w, support, *, dw=None, norm=None, breakpoints=(), id="custom", label=None):
        if not callable(w):
            raise InputError(f"`w` must be a callable w(q), got {type(w).__name__}")
        if dw is not None and not callable(dw):
            raise InputError(f"`dw` must be None or a callable w'(q), got {type(dw).__name__}")
        if isinstance(support, bool) or not isinstance(support, Real) or not math.isfinite(support):
            raise InputError(f"`support` must be a finite number > 0 (in units of h; unbounded kernels "
                             f"are not supported: cut them), got {support!r}")
        support = positive("support", support)
        try:
            bps = tuple(float(b) for b in breakpoints)
        except (TypeError, ValueError):
            raise InputError(f"`breakpoints` must be a sequence of radii in (0, support), got {breakpoints!r}") \
                from None
        if any(not (0.0 < b < support) for b in bps) or list(bps) != sorted(set(bps)):
            raise InputError(f"`breakpoints` must be increasing radii strictly between 0 and `support` = "
                             f"{support:g}, got {breakpoints!r}")
        if not isinstance(id, str) or not id:
            raise InputError(f"`id` must be a non-empty str, got {id!r}")
        if label is not None and not isinstance(label, str):
            raise InputError(f"`label` must be None or a str, got {label!r}")
        self.id = id
        self.label = label if label is not None else id
        self.support = support
        self.breakpoints = bps
        if dw is not None:            # w'(0) = 0 first: otherwise dw/q cannot be tabulated near 0
            q = np.linspace(0.0, support, 257)[:-1]
            d = _call(dw, "dw", q)
            if abs(d[0]) > _DW0 * max(float(np.max(np.abs(d))), np.finfo(float).tiny):
                raise InputError(f"`dw` must vanish at q = 0 (w'(q)/q finite there), got dw(0) = {d[0]!r}")
        table = _Table(w, dw, (0.0, *bps, support))
        if table._derivative_gap > _DW_CHECK:
            raise InputError(f"`dw` is not the derivative of `w`: it differs from the derivative of w's table "
                             f"by {table._derivative_gap:.2e} of max|dw|")
        dwq0 = float(table.dw[0] @ _AT_MINUS_ONE)          # w'(0) from the table of w'
        scale = max(float(np.max(np.abs(table.dw))), np.finfo(float).tiny)
        if abs(dwq0) > _DW0 * scale:
            raise InputError(f"`w` must have w'(0) = 0 (w'(q)/q finite at q = 0), got w'(0) = {dwq0:.6g}")
        self.sigma = _norm(norm, w, table)
        seg = table.segments
        self._record = KernelRecord(
            TABULATED, float(support), np.ascontiguousarray(seg.edges),
            np.ascontiguousarray(np.cumsum(seg.n) - seg.n, dtype=np.int64), np.ascontiguousarray(seg.n),
            np.ascontiguousarray(seg.n / np.diff(seg.edges)), np.ascontiguousarray(table.w),
            np.ascontiguousarray(table.dw), np.ascontiguousarray(table.dw_over_q))
        self.panels = int(seg.n.sum())

    @property
    def record(self):
        return self._record

    @property
    def quadrature_breaks(self) -> tuple:
        """The breakpoints and the integer radii below the support (the quadratures split there)."""
        ints = tuple(float(k) for k in range(1, int(math.ceil(self.support))) if k < self.support)
        return tuple(sorted(set(self.breakpoints) | set(ints)))

    def norm(self, dim: int = 2) -> float:
        """The normalisation sigma_d: given (`norm` of :func:`custom`) or computed in 1-3 D.

        Parameters
        ----------
        dim : int
            Dimension, 1, 2 or 3.

        Raises
        ------
        InputError
            A dimension the given `norm` does not cover.
        """
        if dim in _CD and dim not in self.sigma:
            raise InputError(f"`norm` of kernel {self.id!r} gives sigma_d for d = "
                             f"{', '.join(map(str, sorted(self.sigma)))} only, not {dim}")
        return super().norm(dim)

    def __repr__(self):
        return f"CustomKernel(id={self.id!r}, support={self.support!r}, breakpoints={self.breakpoints!r})"


def custom(w, support, *, dw=None, norm=None, breakpoints=(), id="custom", label=None) -> CustomKernel:
    r"""A kernel from your own radial shape w(q), usable wherever a built-in kernel is.

    .. math:: W(s, h) = \frac{\sigma_d}{h^d}\,w(q), \qquad q = s/h, \qquad w = 0 \text{ for } q \ge S.

    Parameters
    ----------
    w : callable
        The shape w(q) for 0 <= q < `support` (dimensionless), vectorised over numpy arrays or
        scalar (both are accepted; it is only called here, at construction). Must be finite
        there and smooth between `breakpoints`; w'(0) = 0 (w'(q)/q finite at q = 0).
    support : float
        The support radius S in units of h, finite, > 0. The support is open (as for the
        built-in kernels): w = w' = 0 for q >= S, whatever ``w(S)`` is, so a kernel cut at
        S jumps there.
    dw : callable, optional
        w'(q), as `w`. Without it, w' is the derivative of the table of w (see the module notes:
        about 1e-11 of max|w'|, w'/q 1e-9 near q = 0).
    norm : float or dict, optional
        sigma_d: a number is sigma_2 (2-D only), a dict maps dims (1, 2, 3) to sigma_d; a kernel
        with a given `norm` has only those dims. Default: sigma_d = 1 / (integral of w over
        R^d), computed numerically for d = 1, 2, 3.
    breakpoints : sequence of float, optional
        Increasing radii in (0, `support`), in units of h, where w changes its piece (a kink or
        a jump): the tables and the quadratures split there.
    id : str, optional
        The kernel's id in reports and tables (not registered in ``KERNELS``).
    label : str, optional
        Display name; default `id`.

    Returns
    -------
    CustomKernel
        Pass it as ``kernel=`` to ``sphverify.laplacian``, ``simulate``, ``verify_operator``, ...

    Raises
    ------
    InputError
        Naming the argument: `w` (or `dw`) not callable, not finite, not normalisable (integral
        <= 0), w'(0) != 0, or not smooth between `breakpoints` (the tables cannot reach
        ``TOLERANCE`` = 1e-13 relative: declare the kink in `breakpoints`); `dw` not the
        derivative of `w`; `support` <= 0 or infinite; `breakpoints` outside (0, `support`) or
        not increasing; `norm` with a dim outside 1, 2, 3 or a sigma that is not > 0.

    Notes
    -----
    PySPH's Gaussian (``pysph.base.kernels.Gaussian``) is cut at q = 3 but neither shifted
    nor renormalised for the cut: its value jumps by e^{-9} there and its 2-D integral is
    1 - e^{-9}, not 1. Express it with its own sigma_2 = 1/pi:

    >>> import numpy as np, math
    >>> from sphverify.kernels import custom
    >>> pysph_gaussian = custom(lambda q: np.exp(-q * q), 3.0, dw=lambda q: -2.0 * q * np.exp(-q * q),
    ...                         norm=1.0 / math.pi, id="pysph-gaussian")
    >>> bool(abs(pysph_gaussian.shape(2.9999) - math.exp(-2.9999**2)) < 1e-13), pysph_gaussian.shape(3.0)
    (True, 0.0)

    (the built-in ``gaussian3`` is the shifted and renormalised kernel, e^{-q^2} - e^{-9}). A
    piecewise kernel declares its pieces: the cubic spline is
    ``custom(w, 2.0, breakpoints=(1.0,))``.
    """
    return CustomKernel(w, support, dw=dw, norm=norm, breakpoints=breakpoints, id=id, label=label)
