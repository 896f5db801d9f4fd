import numpy as np

from ._base import Wall
from . import _jit

__all__ = ["GPU0M"]


class GPU0M(Wall):
    r"""Ghost particles carrying the wall velocity (U0M): :math:`\tilde u(y') = U_w` (seed, eq. 14)."""

    id = "gp-u0m"
    label = "GP-U0M"
    code = _jit.GP_U0M

    def extension_polynomial(self, field, y, Uw=0.0):
        return np.full((1, np.size(y)), float(Uw))
