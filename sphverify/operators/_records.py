"""The named records the continuous integrators' compiled code takes (module level, for numba).

Compiled functions unpack them into locals at the top; the inner quadrature loops see the
same scalars and arrays as before. A field enters as ``fields.FieldParts`` (``Field.parts``).
"""
from collections import namedtuple

import numpy as np

__all__ = ["KernelQuadrature", "WallModel", "kernel_quadrature", "wall_model"]

#: A kernel as the quadratures need it: its ``record`` (``kernels._records.KernelRecord``), the radius ``radius_q`` beyond
#: which it is neglected and the radii ``breaks_q`` where the integrand is split, in units of h
#: (``Kernel.quadrature_radius``, ``Kernel.quadrature_breaks``).
KernelQuadrature = namedtuple("KernelQuadrature", ["record", "radius_q", "breaks_q"])

#: A wall model as the integrands need it: its private ``wall_code``, the wall velocity ``Uw`` and its
#: ``walls._jit.WallExtension`` ``ext`` (Morris's beta_max; the pre-pass table of Adami and Marrone).
WallModel = namedtuple("WallModel", ["wall_code", "Uw", "ext"])


def kernel_quadrature(kernel) -> KernelQuadrature:
    """The :data:`KernelQuadrature` of a resolved `kernel` (``Kernel``): its record, float radius, float breaks."""
    return KernelQuadrature(kernel.record, float(kernel.quadrature_radius),
                            np.asarray(kernel.quadrature_breaks, dtype=float))


def wall_model(wall, Uw, ext=None) -> WallModel:
    """The :data:`WallModel` of a resolved `wall` (``Wall``) with wall velocity `Uw` (float).

    `ext` is its ``WallExtension`` (``wall_tables.wall_extension``); default the plain record,
    which is all a wall without a pre-pass needs.
    """
    return WallModel(int(wall.code), float(Uw), wall.plain_extension() if ext is None else ext)
