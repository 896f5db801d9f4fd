import numpy as np

from ._base import Wall
from . import _jit

__all__ = ["GPASM"]


class GPASM(Wall):
    r"""Ghost particles, anti-symmetric mirroring (ASM).

    The ghost of the fluid point at height d sits at -d with tangential
    velocity :math:`2U_w - u(d)`, so :math:`\tilde u(y') = 2U_w - f(-y')`.
    The extended field minus Uw is odd about the wall (seed, eq. 13).
    """

    id = "gp-asm"
    label = "GP-ASM"
    code = _jit.GP_ASM

    def extension_polynomial(self, field, y, Uw=0.0):
        c = field.poly
        b = -c * (-1.0) ** np.arange(c.size)
        b[0] += 2.0 * Uw
        return np.repeat(b[:, None], np.size(y), axis=1)
