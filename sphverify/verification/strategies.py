"""Hypothesis strategies for manufactured fields and wall probes (reusable in user tests).

All strategies are keyword-only and take sub-strategies with defaults; dependent
parameters are drawn after the ones they depend on (h before the wavenumbers of
a sine field, the kernel before the height of a probe inside its support).
"""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ..fields import Field, Polynomial, SineSum
from ..kernels import KERNELS
from ..operators import OPERATORS

__all__ = ["smooth_fields", "no_slip_fields", "affine_no_slip_fields", "wall_probes",
           "kernel_ids", "operator_ids"]

kernel_ids = st.sampled_from(KERNELS.ids())
operator_ids = st.sampled_from(OPERATORS.ids())

_coef = st.floats(-3.0, 3.0, allow_nan=False, allow_infinity=False, width=64)


def _check_strategy(name, value):
    if not isinstance(value, st.SearchStrategy):
        raise TypeError(f"`{name}` must be a hypothesis strategy, got {value!r}; "
                        f"wrap a constant in st.just({value!r})")


@st.composite
def smooth_fields(draw, *, h: float = 0.1, max_degree: int = 6, max_sines: int = 3,
                  coefficients=_coef) -> Field:
    """A polynomial of degree <= `max_degree` or a constant plus <= `max_sines` sines.

    Wavenumbers are drawn as k h in [0, 1.5], so every field is resolved by the
    kernel at smoothing length `h`.

    Parameters
    ----------
    h : float, optional
        The smoothing length the sines must be resolved at, > 0.
    max_degree : int, optional
        Largest polynomial degree, >= 1.
    max_sines : int, optional
        Largest number of sine terms, >= 1.
    coefficients : hypothesis strategy of float, optional
        The polynomial coefficients and the constant of a sine field.

    Raises
    ------
    TypeError
        If `coefficients` is not a hypothesis strategy.
    """
    _check_strategy("coefficients", coefficients)
    if draw(st.booleans(), label="polynomial"):
        deg = draw(st.integers(1, max_degree), label="degree")
        c = draw(arrays(np.float64, deg + 1, elements=coefficients), label="coefficients")
        return Polynomial(c)
    n = draw(st.integers(1, max_sines), label="sines")
    terms = [(draw(st.floats(-1.0, 1.0), label="amplitude"),
              draw(st.floats(0.0, 1.5), label="k h") / h,
              draw(st.floats(-math.pi, math.pi), label="phase")) for _ in range(n)]
    return SineSum(terms, offset=draw(coefficients, label="offset"))


@st.composite
def no_slip_fields(draw, *, h: float = 0.1, **kwargs):
    """(field, Uw) with Uw = f(0) exactly, i.e. no slip at the wall.

    Parameters
    ----------
    h : float, optional
        As for :func:`smooth_fields`.
    **kwargs
        The other options of :func:`smooth_fields` (`max_degree`, `max_sines`, `coefficients`).
    """
    f = draw(smooth_fields(h=h, **kwargs))
    return f, float(f.value(0.0))


@st.composite
def affine_no_slip_fields(draw, *, slopes=_coef, wall_velocities=st.floats(-10.0, 10.0)):
    """(field, Uw) with f = Uw + a y.

    Parameters
    ----------
    slopes : hypothesis strategy of float, optional
        The slope `a`.
    wall_velocities : hypothesis strategy of float, optional
        The wall velocity `Uw`.

    Raises
    ------
    TypeError
        If `slopes` is not a hypothesis strategy.
    """
    _check_strategy("slopes", slopes)
    Uw = draw(wall_velocities, label="Uw")
    return Polynomial([Uw, draw(slopes, label="slope")]), Uw


@st.composite
def wall_probes(draw, *, kernels=kernel_ids, h=st.floats(1e-3, 0.5)):
    """(kernel id, h, y) with y inside the kernel's support (or 4h for the Gaussian).

    Parameters
    ----------
    kernels : hypothesis strategy of str, optional
        Kernel ids (default: every id of ``KERNELS``).
    h : hypothesis strategy of float, optional
        Smoothing lengths, > 0.

    Raises
    ------
    TypeError
        If `kernels` or `h` is not a hypothesis strategy.
    """
    _check_strategy("kernels", kernels)
    _check_strategy("h", h)
    kid = draw(kernels, label="kernel")
    hh = draw(h, label="h")
    reach = min(KERNELS.resolve(kid).support, 4.0)
    q = draw(st.floats(0.0, reach), label="y/h")
    return kid, hh, q * hh
