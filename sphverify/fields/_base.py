"""Manufactured tangential fields u = (f(y), 0) with exact derivatives."""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from .._jit import njit
from . import _jit

__all__ = ["Field", "FieldParts"]

#: A field as the compiled code takes it (``Field.parts``): the polynomial coefficients ``poly``
#: (increasing powers) and the sine terms' amplitudes ``amp``, wavenumbers ``wav`` and phases
#: ``phase``, each a contiguous float array. The compiled functions take the four arrays as
#: separate arguments (``*field.parts``).
FieldParts = namedtuple("FieldParts", ["poly", "amp", "wav", "phase"])


@njit(error_model="numpy")
def _map_value(poly, amp, wav, phase, y, out):
    for i in range(y.size):
        out[i] = _jit.value(poly, amp, wav, phase, y[i])


@njit(error_model="numpy")
def _map_derivative(poly, amp, wav, phase, y, order, out):
    for i in range(y.size):
        out[i] = _jit.derivative(poly, amp, wav, phase, y[i], order)


@njit(error_model="numpy")
def _map_secant(poly, amp, wav, phase, y, out):
    for i in range(y.size):
        out[i] = _jit.secant(poly, amp, wav, phase, y[i])


class Field:
    r"""A tangential field :math:`f(y) = \sum_k c_k y^k + \sum_j a_j \sin(k_j y + \varphi_j)`.

    Every manufactured field of sphverify is of this form, so compiled code
    takes any of them as four arrays (``parts``). Fields add and scale:
    ``2 * Linear() + Quadratic()`` is a field.

    Parameters
    ----------
    poly : array_like
        Polynomial coefficients :math:`c_0, c_1, \dots` in increasing powers.
    sines : sequence of (amplitude, wavenumber, phase)
        Sine terms.
    """

    id = "field"
    label = "field"

    def __init__(self, poly=(0.0,), sines=()):
        poly = np.atleast_1d(np.asarray(poly, dtype=float))
        sines = np.asarray(sines, dtype=float).reshape(-1, 3)
        if poly.ndim != 1 or not np.all(np.isfinite(poly)) or not np.all(np.isfinite(sines)):
            raise ValueError("`poly` and `sines` must be finite numbers")
        self.poly = poly
        self.sines = sines

    @property
    def parts(self) -> FieldParts:
        """:data:`FieldParts` (poly, amplitudes, wavenumbers, phases) as contiguous float arrays."""
        s = self.sines
        return FieldParts(np.ascontiguousarray(self.poly), np.ascontiguousarray(s[:, 0]),
                          np.ascontiguousarray(s[:, 1]), np.ascontiguousarray(s[:, 2]))

    @property
    def is_polynomial(self) -> bool:
        return self.sines.shape[0] == 0

    def _eval(self, fn, y, *extra):
        ya = np.asarray(y, dtype=float)
        flat = np.ascontiguousarray(ya.ravel())
        out = np.empty(flat.size)
        fn(*self.parts, flat, *extra, out)
        return out.reshape(ya.shape) if ya.ndim else float(out[0])

    def value(self, y):
        """f(y) for array_like `y` (any shape; a float for a scalar)."""
        return self._eval(_map_value, y)

    __call__ = value

    def d1(self, y):
        """f'(y)."""
        return self._eval(_map_derivative, y, 1)

    def d2(self, y):
        """f''(y): the exact Laplacian of u = (f(y), 0)."""
        return self._eval(_map_derivative, y, 2)

    def d4(self, y):
        """f''''(y), the leading bulk error term of the SPH Laplacian."""
        return self._eval(_map_derivative, y, 4)

    def laplacian(self, y):
        """Exact Laplacian f''(y)."""
        return self.d2(y)

    def secant(self, y):
        """(f(y) - f(0)) / y, computed without cancellation; f'(0) at y = 0."""
        return self._eval(_map_secant, y)

    # ---------------------------------------------------------------- algebra
    def __add__(self, other):
        if not isinstance(other, Field):
            return NotImplemented
        n = max(self.poly.size, other.poly.size)
        poly = np.zeros(n)
        poly[: self.poly.size] += self.poly
        poly[: other.poly.size] += other.poly
        return Field(poly, np.vstack([self.sines, other.sines]))

    def __mul__(self, a):
        a = float(a)
        s = self.sines.copy()
        s[:, 0] *= a
        return Field(self.poly * a, s)

    __rmul__ = __mul__

    def __repr__(self):
        return f"{type(self).__name__}(poly={self.poly.tolist()}, sines={self.sines.tolist()})"
