import numpy as np

from ._base import Wall
from . import _jit

__all__ = ["NoWall"]


class NoWall(Wall):
    """No wall: the field's own formula continued to y' < 0 (the bulk reference)."""

    id = "none"
    label = "no wall"
    discrete = False
    code = _jit.NONE

    def extension_polynomial(self, field, y, Uw=0.0):
        return np.repeat(field.poly[:, None], np.size(y), axis=1)
