import numpy as np

from ._base import Wall
from . import _jit

__all__ = ["FFP"]


class FFP(Wall):
    r"""Fixed fluid particles moving with the wall: :math:`\tilde u(y') = U_w`.

    At the continuous level FFP fills y' < 0 with the wall velocity and is
    therefore identical to GP-U0M (seed, section IV.B); the two differ only at
    the discrete level, where FFP's particles sit on a fixed lattice and
    GP-U0M's ghosts mirror the current fluid particles.
    """

    id = "ffp"
    label = "FFP"
    code = _jit.FFP

    def extension_polynomial(self, field, y, Uw=0.0):
        return np.full((1, np.size(y)), float(Uw))
