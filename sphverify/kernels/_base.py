"""Radial SPH kernels: W(s, h) = sigma_d / h**d * w(q), q = s / h."""
from __future__ import annotations

import numpy as np

from .._validate import positive

__all__ = ["Kernel"]

_DIMS = (1, 2, 3)


class Kernel:
    """A radial kernel given by its dimensionless shape ``w(q)``.

    .. math:: W(s, h) = \\frac{\\sigma_d}{h^d} w(s/h), \\qquad
              \\frac{dW}{ds} = \\frac{\\sigma_d}{h^{d+1}} w'(s/h), \\qquad
              \\frac{1}{s}\\frac{dW}{ds} = \\frac{\\sigma_d}{h^{d+2}} \\frac{w'(q)}{q}.

    Subclasses set ``id``, ``label`` (display name), ``support`` (radius in units of h, ``inf`` when
    unbounded), ``breakpoints`` (radii in units of h where ``w`` changes its
    polynomial piece, support edge excluded), ``sigma`` (dict d -> sigma_d)
    and the compiled scalar shape functions ``_w``, ``_dw`` and ``_dw_over_q``
    (the last is w'(q)/q, finite at q = 0). The support is open: w = w' = 0
    for q >= support, so a pair exactly at the edge does not interact.
    ``code`` is the private integer that compiled loops branch on, through the kernel's
    ``record`` (a ``_records.KernelRecord``: the code and, for a tabulated kernel, its tables).
    ``quadrature_radius`` and ``quadrature_breaks`` tell the continuous
    integrators where to truncate (beyond it w' q^7 < 1e-28) and where to split.
    """

    id: str = ""
    label: str = ""
    support: float = np.inf
    breakpoints: tuple = ()
    sigma: dict = {}
    code: int = -1

    @property
    def record(self):
        """The ``_records.KernelRecord`` compiled code takes this kernel by (built-in: empty tables)."""
        cls = type(self)
        if cls.__dict__.get("_record") is None:
            from ._records import builtin_record

            cls._record = builtin_record(cls.code)
        return cls._record

    @property
    def quadrature_radius(self) -> float:
        return self.support

    @property
    def quadrature_breaks(self) -> tuple:
        return self.breakpoints

    # ------------------------------------------------------------------ shape
    def shape(self, q):
        """w(q), shape of `q`.

        Parameters
        ----------
        q : array_like
            Dimensionless radii s / h >= 0 (a float for a scalar).
        """
        return self._map("shape", q)

    def shape_derivative(self, q):
        """w'(q), shape of `q`.

        Parameters
        ----------
        q : array_like
            Dimensionless radii s / h >= 0.
        """
        return self._map("shape_derivative", q)

    def shape_derivative_over_q(self, q):
        """w'(q) / q, finite at q = 0; shape of `q`.

        Parameters
        ----------
        q : array_like
            Dimensionless radii s / h >= 0.
        """
        return self._map("shape_derivative_over_q", q)

    def _map(self, name, q):
        """The compiled ``_jit.<name>(record, q)`` over the elements of `q`: the one path of every level."""
        from . import _jit

        qa = np.asarray(q, dtype=float)
        out = _jit.MAPS[name](self.record, np.ascontiguousarray(qa.ravel()))
        return out.reshape(qa.shape) if qa.ndim else float(out[0])

    # ---------------------------------------------------------------- dimensional
    def norm(self, dim: int = 2) -> float:
        """The normalisation sigma_d such that the integral of W over R^d is 1.

        Parameters
        ----------
        dim : int
            Dimension, 1, 2 or 3.
        """
        if dim not in _DIMS:
            raise ValueError(f"`dim` must be one of {_DIMS}, got {dim!r}")
        return self.sigma[dim]

    def w(self, s, h, dim: int = 2):
        """W(s, h) in `dim` dimensions; shape of `s`.

        Parameters
        ----------
        s : array_like
            Distances >= 0, in the units of `h`.
        h : float
            Smoothing length, > 0.
        dim : int
            Dimension, 1, 2 or 3.
        """
        return self._scaled(self.shape, s, h, dim, 0)

    def dwds(self, s, h, dim: int = 2):
        """dW/ds(s, h); shape of `s`.

        Parameters
        ----------
        s, h, dim
            As for :meth:`w`.
        """
        return self._scaled(self.shape_derivative, s, h, dim, 1)

    def dwds_over_s(self, s, h, dim: int = 2):
        """(1/s) dW/ds(s, h), the radial factor of both viscous operators (negative); shape of `s`.

        Parameters
        ----------
        s, h, dim
            As for :meth:`w`.
        """
        return self._scaled(self.shape_derivative_over_q, s, h, dim, 2)

    def _scaled(self, fn, s, h, dim, extra):
        """sigma_d / h^(dim + extra) * fn(s / h): W (extra 0), dW/ds (1), (1/s) dW/ds (2)."""
        h = positive("h", h)
        return self.norm(dim) / h ** (dim + extra) * fn(np.asarray(s, dtype=float) / h)

    def radius(self, h) -> float:
        """Support radius ``support * h`` (inf for unbounded kernels).

        Parameters
        ----------
        h : float
            Smoothing length, > 0.
        """
        return self.support * positive("h", h)

    def __repr__(self):
        return f"{type(self).__name__}()"
