import numpy as np

from ..errors import InputError
from ._base import Wall
from . import _jit

__all__ = ["Takeda"]


class Takeda(Wall):
    r"""Takeda et al. (1994) imaginary particles, one field per evaluation point.

    .. math:: \tilde u(y') = U_w - \frac{|y'|}{y}\,(f(y) - U_w), \qquad y' < 0.

    At y = 0 the limit :math:`U_w - |y'| f'(0)` exists only without slip
    (f(0) = Uw); with slip the extension grows like 1/y and y = 0 is refused.

    References
    ----------
    .. [1] H. Takeda, S. M. Miyama, M. Sekiya, Prog. Theor. Phys. 92 (1994) 939-960.
    """

    id = "takeda"
    label = "Takeda"
    code = _jit.TAKEDA
    per_point = True

    def check(self, field, y, Uw):
        slip = float(field.value(0.0)) - float(Uw)
        if slip != 0.0 and np.any(np.asarray(y) == 0.0):
            raise InputError(
                f"`y` contains 0 but wall 'takeda' is undefined at y = 0 with slip: "
                f"f(0) - Uw = {slip!r} != 0 (its Laplacian diverges like 1/y); "
                f"use y > 0 or a field with f(0) = Uw")

    def extension_polynomial(self, field, y, Uw=0.0):
        y = np.atleast_1d(np.asarray(y, dtype=float))
        m = np.empty(y.size)
        _jit.map_takeda_slope(*field.parts, y, float(Uw), m)
        return np.vstack([np.full(y.size, float(Uw)), m])
