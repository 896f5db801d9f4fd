"""Radial SPH kernels, by id: see ``KERNELS.ids()``."""
from .._registry import Registry
from ._base import Kernel
from .gaussian import Gaussian, Gaussian3
from .custom import CustomKernel, custom
from .splines import CubicSpline, QuinticSpline
from .wendland import WendlandC2, WendlandC4

__all__ = ["KERNELS", "Kernel", "Gaussian", "Gaussian3", "WendlandC2", "WendlandC4",
           "CubicSpline", "QuinticSpline", "CustomKernel", "custom"]

KERNELS: Registry[Kernel] = Registry("kernel", Kernel)
for _cls in (Gaussian, Gaussian3, WendlandC2, WendlandC4, CubicSpline, QuinticSpline):
    KERNELS.register(_cls())
_codes = sorted(k.code for k in KERNELS)
if _codes != list(range(len(_codes))):  # the compiled dispatcher relies on these codes
    raise RuntimeError(f"kernel codes must be 0..{len(_codes) - 1}, got {_codes}")
