"""Boundary checks shared by the verification layer (each message names the argument), and the
JSON conversion of its records."""
from __future__ import annotations

import math

import numpy as np

from .._validate import finite, finite_array, nonnegative_array
from ..errors import InputError

__all__ = ["vector", "ladder", "samples", "nonnegative_samples", "finite", "json_safe"]


def vector(name: str, a, n: int | None) -> np.ndarray:
    """`a` as a 1-D float array (not yet checked to be finite), of length `n` when `n` is given.

    Parameters
    ----------
    name : str
        The argument's name in messages.
    a : array_like
        What the caller passed.
    n : int or None
        The required length (one entry per h), or None for any length.

    Raises
    ------
    TypeError
        If `a` is not numeric.
    InputError
        If `a` is not 1-D or has the wrong length.
    """
    try:
        arr = np.asarray(a, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"`{name}` must be a sequence of real numbers, got {type(a).__name__}") from None
    if arr.ndim != 1:
        raise InputError(f"`{name}` must be one-dimensional, got shape {arr.shape}")
    if n is not None and arr.size != n:
        raise InputError(f"`{name}` must have one entry per h ({n}), got {arr.size}")
    return arr


def ladder(name: str, h, min_points: int = 2) -> np.ndarray:
    """`h` as a float array: 1-D, at least `min_points`, finite, > 0, strictly monotone.

    Parameters
    ----------
    name : str
        The argument's name in messages.
    h : array_like
        The resolutions.
    min_points : int, optional
        The fewest points allowed.

    Raises
    ------
    InputError, TypeError
        Naming `name`, when `h` is not such a ladder.
    """
    arr = vector(name, h, None)
    if arr.size < min_points:
        raise InputError(f"`{name}` must have at least {min_points} points, got {arr.size}")
    arr = finite_array(name, arr)
    if (arr <= 0).any():
        i = int(np.argmax(arr <= 0))
        raise InputError(f"`{name}` must be > 0; element {i} is {arr[i]!r}")
    step = np.diff(arr)
    if not ((step < 0).all() or (step > 0).all()):   # a repeated or zig-zag h has no slope
        i = int(np.argmax(np.sign(step) != np.sign(step[0]))) if (step != 0).all() else int(np.argmax(step == 0))
        raise InputError(f"`{name}` must be strictly monotone (all decreasing or all increasing); "
                         f"got {name}[{i}] = {arr[i]!r}, {name}[{i + 1}] = {arr[i + 1]!r}")
    return arr


def samples(name: str, a, n: int) -> np.ndarray:
    """One finite float per h.

    Parameters
    ----------
    name : str
        The argument's name in messages.
    a : array_like
        The values.
    n : int
        The number of h (the required length).
    """
    return finite_array(name, vector(name, a, n))


def nonnegative_samples(name: str, a, n: int) -> np.ndarray:
    """One finite float >= 0 per h (an error magnitude).

    Parameters
    ----------
    name : str
        The argument's name in messages.
    a : array_like
        The error magnitudes.
    n : int
        The number of h (the required length).
    """
    return nonnegative_array(name, vector(name, a, n))


def json_safe(x):
    """`x` for JSON: non-finite floats as strings, tuples and lists as lists (recursively).

    Parameters
    ----------
    x : object
        A number, string, None, or a (nested) tuple or list of them.
    """
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x
