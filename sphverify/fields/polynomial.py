"""Polynomial manufactured fields, including the steady channel profiles."""
from __future__ import annotations

import math

from .._validate import finite, positive
from ._base import Field

__all__ = ["Polynomial", "Linear", "Quadratic", "Couette", "Poiseuille"]


class Polynomial(Field):
    r"""General polynomial :math:`f(y) = \sum_k c_k y^k` (coefficients in increasing powers)."""

    id = "polynomial"
    label = "polynomial"

    def __init__(self, coefficients=(0.0, 1.0)):
        super().__init__(poly=coefficients)


class Linear(Polynomial):
    r"""Linear shear :math:`f = a\,y + b`; the paper's field is a = 1, b = 0 (f'' = 0)."""

    id = "linear"
    label = "u = y"

    def __init__(self, slope=1.0, offset=0.0):
        super().__init__((finite("offset", offset), finite("slope", slope)))


class Quadratic(Polynomial):
    r""":math:`f = c\,y^2/2` with c = 1 by default, so f'' = c (the paper's field)."""

    id = "quadratic"
    label = "u = y²/2"

    def __init__(self, curvature=1.0):
        super().__init__((0.0, 0.0, 0.5 * finite("curvature", curvature)))


class Couette(Polynomial):
    r"""Steady plane Couette flow :math:`f = U_{top}\,y/B` (wall at rest at y = 0).

    Defaults: U_top = 1, B = 1 (the paper's scene).
    """

    id = "couette"
    label = "Couette profile"

    def __init__(self, U_top=1.0, B=1.0):
        self.U_top, self.B = finite("U_top", U_top), positive("B", B)
        super().__init__((0.0, self.U_top / self.B))


class Poiseuille(Polynomial):
    r"""Steady plane Poiseuille flow :math:`f = G\,y(B - y)/(2\nu)`, f'' = -G/nu.

    Defaults are the paper's scene: G = -(dP/dx)/rho = 1, B = 1 and Re = U0 B / nu = 10
    on the centre-line velocity :math:`U_0 = G B^2/(8\nu)`, so that
    :math:`\nu = \sqrt{G B^3/(8\,Re)} = 1/\sqrt{80}` and :math:`U_0 = \sqrt{80}/8`.
    """

    id = "poiseuille"
    label = "Poiseuille profile"

    def __init__(self, G=1.0, nu=None, B=1.0, Re=10.0):
        self.G, self.B = finite("G", G), positive("B", B)
        if nu is None:
            nu = math.sqrt(abs(self.G) * self.B**3 / (8.0 * positive("Re", Re)))
        self.nu = positive("nu", nu)
        c = self.G / (2.0 * self.nu)
        super().__init__((0.0, c * self.B, -c))

    @property
    def U0(self) -> float:
        """Centre-line velocity G B^2 / (8 nu)."""
        return self.G * self.B**2 / (8.0 * self.nu)
