"""Channel scenes: an x-periodic channel (-L/2, L/2] x [0, B], bottom wall at rest."""
from __future__ import annotations

import math

import numpy as np

from .._validate import choice, finite, positive
from ..errors import InputError
from ._lattice import lattice_rows
from .physics import Physics

__all__ = ["Scene", "TRANSIENT_METHODS", "sine_terms"]

#: Evaluation methods of :meth:`Scene.velocity`.
TRANSIENT_METHODS = ("auto", "sine", "erfc")

#: ``auto`` uses the image (erfc) series below this dimensionless time
#: :math:`\tau = \nu t / B^2` and the sine series above it.
_TAU_SWITCH = 0.25

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(64)


def _series(method: str, tau: float) -> str:
    """The series `method` names (``auto``: ``erfc`` below :data:`_TAU_SWITCH`, else ``sine``)."""
    if method == "auto":
        return "erfc" if tau < _TAU_SWITCH else "sine"
    return method


class Scene:
    r"""An x-periodic channel flow: domain (-L/2, L/2] x [0, B], density 1.

    The transient is :math:`u_t = \nu u_{yy} + G` with u(0, t) = 0,
    u(B, t) = ``U_top`` and u(y, 0) = 0 (start from rest). Subclasses set
    ``id``, ``nu``, ``G``, ``U_top``, ``tol_stop`` and the two series.

    Conventions: 2D, nondimensional, bottom wall at y = 0 at rest, top wall at
    y = B moving at ``U_top`` in +x; kinetic energies are per unit depth,
    :math:`E = \tfrac12\rho\int u^2\,dA` over one periodic cell of length L.
    """

    id = ""
    label = ""
    U_bottom = 0.0
    U_top = 0.0
    G = 0.0
    nu = 1.0
    B = 1.0
    L = 2.0
    #: The paper's stopping tolerance on |E^{n+nc} - E^n| / E0 (its eq. 16).
    tol_stop = 1e-5
    #: Number of consecutive steps nc of the stopping criterion.
    nc = 10

    # -------------------------------------------------------------- physics
    @property
    def physics(self) -> Physics:
        """The physics parts this scene uses (:class:`Physics`), derived from its parameters.

        The channel flow: viscous, x-periodic, both walls, x-velocity only; a body
        force iff G != 0, moving walls iff a wall velocity is nonzero. Started from
        rest or from the steady profile, the particles stay at rest unless a body
        force or a moving wall drives them.
        """
        body, moving = self.G != 0.0, self.U_bottom != 0.0 or self.U_top != 0.0
        return Physics(body_force=body, moving_walls=moving, particles_move=body or moving)

    # --------------------------------------------------------------- steady
    @property
    def steady_field(self):
        """The exact steady profile as a :class:`sphverify.fields.Field`."""
        raise NotImplementedError(f"scene {self.id!r} does not define `steady_field`")

    def steady(self, y):
        """Exact steady velocity u(y).

        Parameters
        ----------
        y : array_like
            Heights, in units of B (0 at the bottom wall).

        Returns
        -------
        ndarray
            Shape ``np.shape(y)``.
        """
        return self.steady_field.value(y)

    def wall_shear_exact(self) -> tuple[float, float]:
        r"""Exact steady wall shear stress :math:`\rho\nu\,\partial_y u` at (y = 0, y = B)."""
        f = self.steady_field
        return (self.nu * float(f.d1(0.0)), self.nu * float(f.d1(self.B)))

    def kinetic_energy_exact(self) -> float:
        r"""Continuum :math:`E_0 = \tfrac12 L\int_0^B u(y)^2\,dy` of the steady profile (closed form)."""
        raise NotImplementedError(f"scene {self.id!r} does not define `kinetic_energy_exact`")

    def kinetic_energy_lattice(self, dx: float) -> float:
        r"""Lattice sum :math:`\tfrac12\sum_a dx^2 u(y_a)^2` of the steady profile.

        The fluid particles sit at ((i + 1/2) dx, (j + 1/2) dx), i < L/dx, j < B/dx,
        so this is the midpoint rule of the continuum integral.

        Parameters
        ----------
        dx : float
            Particle spacing, > 0, with B/dx and L/dx integers (within 1e-9).

        Raises
        ------
        InputError
            If B/dx or L/dx is not an integer (:func:`~sphverify.scenes.lattice_rows`).
        """
        ny = lattice_rows(self.B, dx)
        nx = lattice_rows(self.L, dx)
        y = (np.arange(ny) + 0.5) * (self.B / ny)
        return 0.5 * (self.B / ny) ** 2 * nx * float(np.sum(self.steady(y) ** 2))

    # ------------------------------------------------------------ transient
    def tau(self, t) -> np.ndarray:
        """Dimensionless time nu t / B^2.

        Parameters
        ----------
        t : array_like
            Times.

        Returns
        -------
        ndarray
            Shape ``np.shape(t)``.
        """
        return self.nu * np.asarray(t, dtype=float) / self.B**2

    def velocity(self, y, t, *, method="auto", tol=1e-13):
        r"""Start-up velocity u(y, t) from rest (Morris, Fox & Zhu 1997).

        Parameters
        ----------
        y : array_like
            Heights in [0, B].
        t : float
            Time >= 0 (t = 0 gives the rest state).
        method : {"auto", "sine", "erfc"}
            ``sine``: the eigenfunction series of Morris et al.; ``erfc``: the
            image series (fast at small t, free of the Gibbs oscillation of the
            sine series at the moving wall, but it cancels digits at large t:
            about tau * 1e-14); ``auto``: ``erfc`` for
            :math:`\nu t/B^2 < 0.25`, else ``sine``.
        tol : float
            Bound on the truncated tail of the chosen series (absolute, in
            units of the velocity scale of the scene).

        Returns
        -------
        ndarray
            Shape ``np.shape(y)``.

        Raises
        ------
        InputError
            If `t` < 0 or not finite, any `y` outside [0, B], `tol` <= 0 or
            `method` is unknown.
        """
        t = finite("t", t)
        if t < 0:
            raise InputError(f"`t` must be >= 0, got {t!r}")
        tol = positive("tol", tol)
        choice("method", method, TRANSIENT_METHODS)
        ya = np.asarray(y, dtype=float)
        if not np.all(np.isfinite(ya)) or np.any(ya < 0) or np.any(ya > self.B):
            raise InputError(f"`y` must lie in [0, B] = [0, {self.B}]")
        if t == 0.0:
            return np.where(ya >= self.B, self.U_top, 0.0) * 1.0
        tau = float(self.tau(t))
        eta = ya / self.B
        if _series(method, tau) == "sine":
            return self._sine(eta, tau, tol)
        return self._erfc(eta, tau, tol)

    def wall_shear(self, t, *, method="auto", tol=1e-13) -> tuple[float, float]:
        r"""Exact :math:`\rho\nu\,\partial_y u` at (y = 0, y = B) of the start-up flow at time t > 0.

        The y-derivative of the chosen series, term by term (``auto`` as in
        :meth:`velocity`); as t grows it tends to :meth:`wall_shear_exact`.

        Parameters
        ----------
        t : float
            Time, > 0.
        method : {"auto", "sine", "erfc"}
            The series, as in :meth:`velocity`.
        tol : float
            Bound on the truncated tail of the series, > 0.

        Returns
        -------
        (float, float)
            The shear stress at the bottom and at the top wall.

        Raises
        ------
        InputError
            If `t` <= 0, `tol` <= 0 or `method` is unknown.
        """
        t = positive("t", t)
        tol = positive("tol", tol)
        choice("method", method, TRANSIENT_METHODS)
        tau = float(self.tau(t))
        eta = np.array([0.0, 1.0])
        if _series(method, tau) == "sine":
            d = self._sine_deta(eta, tau, tol)
        else:
            d = self._erfc_deta(eta, tau, tol)
        return (self.nu * float(d[0]) / self.B, self.nu * float(d[1]) / self.B)

    def kinetic_energy(self, t, *, method="auto", tol=1e-13) -> float:
        r"""Exact :math:`E(t) = \tfrac12 L\int_0^B u(y, t)^2\,dy` of the start-up flow.

        Gauss–Legendre quadrature (64 points on each of 16 panels, graded
        towards both walls at small t) of :meth:`velocity`.

        Parameters
        ----------
        t : float
            Time, >= 0.
        method : {"auto", "sine", "erfc"}
            The series of :meth:`velocity`.
        tol : float
            Bound on the truncated tail of the series, > 0.

        Raises
        ------
        InputError
            As :meth:`velocity`.
        """
        t = finite("t", t)
        width = min(0.5, max(8.0 * math.sqrt(max(float(self.tau(t)), 1e-300)), 1e-3))
        edges = np.unique(np.concatenate([np.linspace(0.0, width, 9), np.linspace(1.0 - width, 1.0, 9),
                                          np.linspace(width, 1.0 - width, 3)])) * self.B
        a, b = edges[:-1, None], edges[1:, None]
        yq = 0.5 * (b - a) * _GL_NODES + 0.5 * (a + b)
        wq = 0.5 * (b - a) * _GL_WEIGHTS
        u = self.velocity(np.clip(yq, 0.0, self.B), t, method=method, tol=tol)
        return 0.5 * self.L * float(np.sum(wq * u * u))

    # series, in eta = y / B and tau = nu t / B^2 (subclasses)
    def _sine(self, eta, tau, tol):
        raise NotImplementedError(f"scene {self.id!r} has no sine series")

    def _erfc(self, eta, tau, tol):
        raise NotImplementedError(f"scene {self.id!r} has no image series")

    def _sine_deta(self, eta, tau, tol):
        raise NotImplementedError(f"scene {self.id!r} has no sine series derivative")

    def _erfc_deta(self, eta, tau, tol):
        raise NotImplementedError(f"scene {self.id!r} has no image series derivative")

    def __repr__(self):
        return f"{type(self).__name__}(nu={self.nu!r})"


def sine_terms(decay: float, tol: float, amplitude_bound, *, step: int = 1, start: int = 1) -> int:
    """Smallest N such that the tail sum over n > N (n = start, start+step, ...) of
    amplitude_bound(n) exp(-decay n^2) is below tol (geometric bound on the tail).

    Parameters
    ----------
    decay : float
        The rate in exp(-decay n^2), > 0 (pi^2 tau for the channel series).
    tol : float
        Bound on the tail, > 0.
    amplitude_bound : callable
        ``amplitude_bound(n)``: a bound on the magnitude of the n-th coefficient.
    step : int, optional
        Spacing of the terms (2: odd terms only).
    start : int, optional
        The first term.

    Returns
    -------
    int
        N (at most about 1e7: the search stops there).
    """
    n = start
    while True:
        term = amplitude_bound(n) * math.exp(-decay * n * n)
        ratio = math.exp(-decay * ((n + step) ** 2 - n * n))
        if term / max(1.0 - ratio, 1e-300) * ratio < tol or n > 10**7:
            return n
        n += step
