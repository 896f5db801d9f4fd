"""Viscous operators (SPH Laplacians): mvt, mcgvt."""
from .._registry import Registry
from ._base import MCGVT, MVT, Operator

__all__ = ["OPERATORS", "Operator", "MVT", "MCGVT", "laplacian", "wall_extension"]

OPERATORS: Registry[Operator] = Registry("operator", Operator)
for _cls in (MVT, MCGVT):
    OPERATORS.register(_cls())

from .continuous import laplacian  # noqa: E402  (needs OPERATORS)
from .wall_tables import wall_extension  # noqa: E402
