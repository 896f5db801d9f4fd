r"""Takeda's wall coefficient kappa(d) at the lattice rows of a channel (the row solver's ``takeda="integral"``)."""
from __future__ import annotations

import numpy as np

from ..operators.takeda_kappa import takeda_coefficient

__all__ = ["takeda_row_coefficients"]


def takeda_row_coefficients(channel, *, tol=1e-12):
    r"""kappa at each lattice row's distance to the bottom and to the top wall of a ``Channel``.

    Row j sits at :math:`y_j = (j + \tfrac12)\,dx`; its wall terms in the
    continuous-Takeda solver are :math:`\kappa_{bot}[j]\,(u - U_{bot}) +
    \kappa_{top}[j]\,(u - U_{top})`.

    Parameters
    ----------
    channel : sphverify.solver.discrete.Channel
        Supplies the operator, kernel, h, the row heights and B.
    tol : float
        As in :func:`sphverify.operators.takeda_kappa.takeda_coefficient`.

    Returns
    -------
    bottom, top : ndarray, shape (ny,)
        kappa(y_j) and kappa(B - y_j).

    Raises
    ------
    TypeError
        If `channel` has no ``lattice``, ``operator`` and ``kernel``.
    """
    try:
        lat, op, kern = channel.lattice, channel.operator, channel.kernel
    except AttributeError:
        raise TypeError(f"`channel` must be a sphverify.solver.discrete.Channel, "
                        f"got {type(channel).__name__}") from None
    y = lat.y_rows
    both = takeda_coefficient(op, kern, lat.h, np.concatenate([y, lat.B - y]), tol=tol)
    return both[: y.size].copy(), both[y.size:].copy()
