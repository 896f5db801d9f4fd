"""No-slip wall models by id: ffp, gp-asm, gp-u0m, none, takeda."""
from .._registry import Registry
from ._base import Wall
from .ffp import FFP
from .gp_asm import GPASM
from .gp_u0m import GPU0M
from .none import NoWall
from .takeda import Takeda

__all__ = ["WALLS", "is_discrete", "Wall", "FFP", "GPASM", "GPU0M", "NoWall", "Takeda"]

WALLS: Registry[Wall] = Registry("wall", Wall)
for _cls in (GPASM, GPU0M, FFP, Takeda, NoWall):
    WALLS.register(_cls())


def is_discrete(wall: Wall) -> bool:
    """Registry filter: the walls the particle and row solvers accept (``WALLS.ids(where=is_discrete)``)."""
    return wall.discrete
