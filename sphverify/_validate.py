"""Boundary checks: each names the argument and what is allowed."""
from __future__ import annotations

import math

import numpy as np

from .errors import DivergedError, InputError

__all__ = ["choice", "positive", "finite", "scale", "magnitude", "flag", "nonnegative_array", "finite_array",
           "finite_sequence", "check_finite_result", "SCALE_RANGE"]

#: Allowed magnitudes of the dimensional inputs of the scenes and solvers (lengths, velocities,
#: forcing, Reynolds numbers, h). Within it every derived quantity the solvers form -- nu,
#: U0, E0 ~ U^2 L B, the kernel factor 1/h^4 times a velocity -- stays a normal double with
#: at least 1e50 to spare, so that no product overflows or underflows silently.
SCALE_RANGE = (1e-50, 1e50)


def _show(value) -> str:
    """repr of `value`, cut to 60 characters (a huge int would fill the message)."""
    s = repr(value)
    return s if len(s) <= 60 else s[:57] + "..."


def choice(name: str, value, allowed, *, what: str | None = None) -> str:
    """`value` if it is one of the strings `allowed`; the one check of every string option.

    Parameters
    ----------
    name : str
        The argument as the signature (or the command line) spells it: ``"solver"``, ``"--level"``.
    value
        What the caller passed.
    allowed : iterable of str
        The valid values, in the order the message lists them (a registry's ``ids()``).
    what : str, optional
        The kind of thing in the message ("unknown `what` ..."); default `name` without dashes.

    Raises
    ------
    InputError
        ``unknown <what> <value> for `<name>`; valid: a, b, c`` when `value` is not in `allowed`
        (a non-string included).
    """
    allowed = tuple(allowed)
    if isinstance(value, str) and value in allowed:
        return value
    what = what or name.lstrip("-")
    raise InputError(f"unknown {what} {_show(value)} for `{name}`; valid: {', '.join(allowed)}")


def finite(name: str, value) -> float:
    """`value` as a finite float.

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    value
        What the caller passed.

    Raises TypeError (naming `name`) for non-numbers -- None, strings, bools, complex
    numbers -- and InputError for arrays that are not scalars, and for nan, +-inf and
    numbers too large for a double (a huge int).
    """
    # bool is an int and "0.1" converts with float(): both are almost always a mistake here
    if isinstance(value, (bool, np.bool_, str, bytes, complex, np.complexfloating)):
        raise TypeError(f"`{name}` must be a real number, got {type(value).__name__} {_show(value)}")
    if isinstance(value, np.ndarray) and value.ndim != 0:
        raise InputError(f"`{name}` must be a scalar real number, got an array of shape {value.shape}")
    try:
        v = float(value)
    except OverflowError:
        raise InputError(f"`{name}` must be finite (a double), got {_show(value)}") from None
    except (TypeError, ValueError):
        raise TypeError(f"`{name}` must be a real number, got {type(value).__name__}") from None
    if not math.isfinite(v):
        raise InputError(f"`{name}` must be finite, got {_show(value)}")
    return v


def positive(name: str, value) -> float:
    """`value` as a finite float > 0.

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    value
        What the caller passed.

    Raises
    ------
    InputError
        If `value` is not finite or not > 0 (TypeError as :func:`finite`).
    """
    v = finite(name, value)
    if not v > 0.0:
        raise InputError(f"`{name}` must be finite and > 0, got {_show(value)}")
    return v


def scale(name: str, value) -> float:
    """A positive dimensional input: finite, > 0 and within :data:`SCALE_RANGE`.

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    value
        What the caller passed.
    """
    v = positive(name, value)
    lo, hi = SCALE_RANGE
    if not lo <= v <= hi:
        raise InputError(f"`{name}` must be in [{lo:g}, {hi:g}], got {_show(value)}")
    return v


def magnitude(name: str, value, *, zero=True) -> float:
    """A signed dimensional input: finite with |value| within :data:`SCALE_RANGE` (or 0 if `zero`).

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    value
        What the caller passed.
    zero : bool, optional
        Whether 0 is allowed.
    """
    v = finite(name, value)
    lo, hi = SCALE_RANGE
    if (v == 0.0 and not zero) or (v != 0.0 and not lo <= abs(v) <= hi):
        allowed = f"[{lo:g}, {hi:g}]" + (" or 0" if zero else "")
        raise InputError(f"|`{name}`| must be in {allowed}, got {_show(value)}")
    return v


def flag(name: str, value) -> bool:
    """`value` as a bool; only True/False (Python or numpy) are accepted.

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    value
        What the caller passed.

    Raises
    ------
    TypeError
        For anything else (0 and 1 included).
    """
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"`{name}` must be True or False, got {type(value).__name__} {_show(value)}")
    return bool(value)


def finite_array(name: str, a) -> np.ndarray:
    """`a` as a float array, finite everywhere (any shape).

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    a : array_like
        What the caller passed.

    Raises
    ------
    TypeError
        Strings, complex or non-numeric input.
    InputError
        A non-finite element (the message gives its index).
    """
    if isinstance(a, (str, bytes)) or np.iscomplexobj(a):
        raise TypeError(f"`{name}` must be an array of real numbers, got {type(a).__name__}")
    try:
        arr = np.asarray(a, dtype=float)
    except OverflowError:
        raise InputError(f"`{name}` must be finite everywhere (doubles)") from None
    except (TypeError, ValueError):
        raise TypeError(f"`{name}` must be an array of real numbers, got {type(a).__name__}") from None
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InputError(f"`{name}` must be finite everywhere; element {idx} is {arr[idx]!r}")
    return arr


def finite_sequence(name: str, a) -> np.ndarray:
    """A 1-D sequence of finite reals (a scalar or a 2-D array is refused, not reshaped).

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    a : array_like
        What the caller passed.
    """
    arr = finite_array(name, a)
    if arr.ndim != 1:
        raise InputError(f"`{name}` must be a 1-D sequence of numbers, got shape {arr.shape}")
    return arr


def nonnegative_array(name: str, a, what: str = "") -> np.ndarray:
    """`a` as a finite float array with every element >= 0.

    Parameters
    ----------
    name : str
        The argument's name in messages (as the signature spells it).
    a : array_like
        What the caller passed.
    what : str, optional
        Appended to ">= 0" in the message (e.g. " (distance from the wall, fluid side)").
    """
    arr = finite_array(name, a)
    neg = arr < 0
    if neg.any():
        idx = tuple(int(i) for i in np.argwhere(neg)[0])
        raise InputError(f"`{name}` must be >= 0{what}; element {idx} is {arr[idx]!r}")
    return arr


def check_finite_result(where: str, a: np.ndarray) -> np.ndarray:
    """Raise DivergedError naming the first non-finite entry of a computed result.

    Parameters
    ----------
    where : str
        What produced `a` (the message starts with it).
    a : ndarray
        The result; returned unchanged when finite.
    """
    bad = ~np.isfinite(a)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise DivergedError(f"{where} produced a non-finite value at index {idx}: {a[idx]!r}")
    return a
