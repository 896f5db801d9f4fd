"""What the ``laplacian`` and ``simulate`` commands show: the numbers, built here.

The command line (:mod:`sphverify.cli`) only parses options and prints; the
profile of the continuous Laplacian and the summary of a channel run are
computed by the functions of this module, which return frozen dataclasses with
a ``to_dict`` for the JSON output.

Conventions: wall at y = 0, fluid at y > 0; heights in units of h, ``q = y / h``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..fields import FIELDS
from ..operators import laplacian
from ..scenes import SCENES

__all__ = ["LaplacianProfile", "laplacian_profile", "SimulationSummary", "simulation_summary", "FIXED_TAUS"]

#: Nondimensional times nu t / B^2 at which ``simulate`` reports E_k when the run reaches them.
FIXED_TAUS = (0.1, 1.0, 3.0)


@dataclass(frozen=True)
class LaplacianProfile:
    """The continuous SPH Laplacian on a profile of heights above the wall.

    Attributes
    ----------
    field, wall, operator, kernel : str
        The ids the profile was computed with.
    h : float
        Smoothing length.
    Uw : float
        Wall velocity.
    q : ndarray, shape (points,)
        Heights in units of h.
    y : ndarray, shape (points,)
        Heights ``q * h``.
    value : ndarray, shape (points,)
        The continuous SPH Laplacian at `y`.
    exact : ndarray, shape (points,)
        The exact f'' at `y`.
    """

    field: str
    wall: str
    operator: str
    kernel: str
    h: float
    Uw: float
    q: np.ndarray
    y: np.ndarray
    value: np.ndarray
    exact: np.ndarray

    @property
    def error(self) -> np.ndarray:
        """``value - exact``, shape (points,)."""
        return self.value - self.exact

    def to_dict(self) -> dict:
        """The profile as JSON-ready Python objects (ids, h, Uw and the lists y, value, exact)."""
        return {"field": self.field, "wall": self.wall, "operator": self.operator,
                "kernel": self.kernel, "h": self.h, "Uw": self.Uw, "y": self.y.tolist(),
                "value": self.value.tolist(), "exact": self.exact.tolist()}


def laplacian_profile(field, wall, operator, kernel, h, *, Uw=0.0, y_max=4.0, points=17,
                      method="auto") -> LaplacianProfile:
    """The continuous SPH Laplacian and the exact f'' at ``points`` heights ``0 <= y/h <= y_max``.

    Parameters
    ----------
    field, wall, operator, kernel : str
        Ids of the manufactured field, wall model, viscous operator and kernel.
    h : float
        Smoothing length, > 0 (checked by :func:`sphverify.laplacian`).
    Uw : float, optional
        Wall velocity.
    y_max : float, optional
        Largest height in units of h, finite and >= 0.
    points : int, optional
        Number of equally spaced heights, >= 1.
    method : str, optional
        Evaluation method of :func:`sphverify.laplacian`.

    Returns
    -------
    LaplacianProfile

    Raises
    ------
    InputError
        For ``points < 1``, a non-finite or negative `y_max`, or what :func:`sphverify.laplacian`
        refuses (unknown ids, a bad `h`, slip with a wall model that cannot take it).
    """
    if points < 1:
        raise InputError(f"`--points` must be >= 1, got {points}")
    if not math.isfinite(y_max) or y_max < 0:
        raise InputError(f"`--y-max` must be finite and >= 0, got {y_max}")
    q = np.linspace(0.0, y_max, points)
    y = q * h
    value = laplacian(field, wall, operator, kernel, h, y, Uw, method=method)
    exact = FIELDS.resolve(field).laplacian(y)
    return LaplacianProfile(field, wall, operator, kernel, h, Uw, q, y, value, exact)


@dataclass(frozen=True)
class SimulationSummary:
    """A channel run and its kinetic energy at the fixed times of :data:`FIXED_TAUS`.

    Attributes
    ----------
    result : SimulationResult
        The run.
    energy_at_tau : dict
        ``nu t / B^2`` -> E_k at that time, for the times the run reached.
    """

    result: object
    energy_at_tau: dict

    def to_dict(self) -> dict:
        """The summary as JSON-ready Python objects (floats, lists, the string ids)."""
        r = self.result
        return {"scene": r.scene, "wall": r.wall, "operator": r.operator, "kernel": r.kernel,
                "h": r.h, "dx": r.dx, "eta2": r.eta2, "solver": r.solver, "steps": r.steps,
                "t": float(r.times[-1]), "stopped_by": r.stopped_by,
                "kinetic_energy": float(r.kinetic_energy[-1]),
                "kinetic_energy_exact": r.kinetic_energy_exact,
                "kinetic_energy_exact_lattice": r.kinetic_energy_exact_lattice,
                "deviation": float(r.deviation[-1]), "bulk_bias": r.bulk_bias,
                "energy_at_tau": {str(k): v for k, v in self.energy_at_tau.items()},
                "profile_error_linf": r.profile_error_linf, "profile_error_l2": r.profile_error_l2,
                "wall_shear": [float(s) for s in r.wall_shear],
                "wall_shear_exact": list(r.wall_shear_exact), "wall_time": r.wall_time}


def simulation_summary(result) -> SimulationSummary:
    """E_k of `result` at the fixed times nu t / B^2 of :data:`FIXED_TAUS` that the run reached.

    Parameters
    ----------
    result : SimulationResult
        A run of :func:`sphverify.simulate`; its ``scene`` id gives nu and B.

    Returns
    -------
    SimulationSummary
    """
    scene = SCENES.resolve(result.scene)
    nu_b2 = scene.nu / scene.B ** 2
    fixed = {tau: result.energy_at(tau / nu_b2) for tau in FIXED_TAUS
             if tau / nu_b2 <= result.times[-1]}
    return SimulationSummary(result, fixed)
