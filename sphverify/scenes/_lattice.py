"""Lattice geometry the exact lattice energies need: the number of rows of spacing dx in a length.

It sits in ``scenes`` (below ``solver``) so that a scene's exact lattice sums do not import the
solver; ``sphverify.solver.lattice`` builds its lattice on the same count.
"""
from __future__ import annotations

from .._validate import positive
from ..errors import InputError

__all__ = ["lattice_rows"]


def lattice_rows(B: float, dx: float, *, rtol: float = 1e-9) -> int:
    """Number of lattice rows ``B / dx``, checked to be an integer within `rtol`.

    Parameters
    ----------
    B : float
        The length to fill (a channel width or periodic length), > 0.
    dx : float
        The particle spacing, > 0, in the units of `B`.
    rtol : float, optional
        Relative tolerance on ``B / dx`` being an integer (default 1e-9: absorbs the rounding
        of e.g. ``1 / (0.1 * 0.5)``).

    Returns
    -------
    int
        ``round(B / dx)``, >= 1.

    Raises
    ------
    InputError
        If ``B / dx`` is not within ``rtol`` (relative) of a positive integer, or `B` or `dx`
        is not finite and > 0.
    """
    ratio = positive("B", B) / positive("dx", dx)
    n = round(ratio)
    if n < 1 or abs(ratio - n) > rtol * ratio:
        raise InputError(f"`B/dx` must be a positive integer (within {rtol:g}), got {ratio!r}")
    return int(n)
