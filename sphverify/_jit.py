"""The one place sphverify's compiled functions get their decorator: ``njit``.

Every compiled function in the package is declared with ``from .._jit import njit`` (never
``numba.njit`` directly), so that how they are compiled and cached is decided here once.
"""
from numba import njit

__all__ = ["njit"]
