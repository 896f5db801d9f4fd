"""The state of a channel run, one class per solver: every particle, or one velocity per lattice row.

Both expose the same small interface to ``sphverify.simulate``: ``advance`` runs
explicit steps in compiled code, ``row_velocity``, ``row_spread`` and ``wall_flux``
read the state, ``describe`` names a particle or row for error messages.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .takeda_rows import takeda_row_coefficients
from ._records import stop_rule, time_step
from ._rows_jit import row_laplacian, run_rows

__all__ = ["ParticleState", "RowState", "SOLVERS", "TAKEDA_FORMS"]

#: Solvers of :func:`sphverify.simulate` (``auto`` picks ``rows`` when the scene allows it).
SOLVERS = ("auto", "particles", "rows")
#: Forms of Takeda's wall term: the discrete image sum, or the continuous boundary integral.
TAKEDA_FORMS = ("images", "integral")


class ParticleState:
    """Every fluid particle (and the FFP rows) of a :class:`~sphverify.solver.discrete.Channel`.

    Parameters
    ----------
    channel : Channel
    u_rows : ndarray, shape (ny,)
        Initial velocity of each lattice row.
    checkerboard : float
        Amplitude of :math:`(-1)^{i+j}` added to particle (i, j)'s velocity.
    takeda : {"images", "integral"}
        Takeda's wall term (``integral``: not yet in the particle solver).
    """

    solver = "particles"

    def __init__(self, channel, u_rows, checkerboard=0.0, *, takeda="images"):
        if takeda != "images":
            raise InputError("`takeda` 'integral' runs with solver='rows' only; the particle solver "
                             "sums the imaginary particles ('images')")
        lat = channel.lattice
        self.channel = channel
        self.x, self.y, self.row = lat.fluid()
        col = np.tile(np.arange(lat.nx), lat.ny)
        sign = np.where((col + self.row) % 2 == 0, 1.0, -1.0)
        self.u = np.ascontiguousarray(np.asarray(u_rows, dtype=float)[self.row] + checkerboard * sign)
        self.ffp_x = channel.ffp.x.copy()

    def kinetic_energy(self) -> float:
        return 0.5 * self.channel.lattice.volume * float(np.sum(self.u * self.u))

    def advance(self, steps, uw, nu, G, dt, e0, tol, nc, energy, offset):
        # ``Channel.advance`` runs only the parts the scene's physics turns on (``Skips``)
        return self.channel.advance(self.x, self.y, self.u, self.ffp_x, uw, nu, G, dt, steps, e0, tol, nc,
                                    energy, offset)

    def row_velocity(self) -> np.ndarray:
        lat = self.channel.lattice
        return np.bincount(self.row, weights=self.u, minlength=lat.ny) / lat.nx

    def row_spread(self) -> float:
        """Largest max - min of the velocity within a lattice row."""
        u = self.u.reshape(self.channel.lattice.ny, -1)
        return float(np.max(u.max(axis=1) - u.min(axis=1)))

    def wall_flux(self, uw):
        """(bottom, top): the sum over fluid a of V * (wall k's contribution to (L u)_a)."""
        return self.channel.laplacian(self.x, self.u, uw[0], uw[1], self.ffp_x)[1]

    def describe(self, index) -> str:
        return f"fluid particle {index} at (x, y) = ({self.x[index]:.6g}, {self.y[index]:.6g})"


class RowState:
    r"""One velocity :math:`u_j` and one x-offset :math:`s_j` (mod dx) per lattice row (``_rows_jit``).

    Exact for x-periodic shear flows with v = 0 and no pressure: every particle
    of a row then keeps the row's velocity. The checkerboard becomes :math:`(-1)^j`
    (the row model has no modes that vary along x).
    """

    solver = "rows"

    def __init__(self, channel, u_rows, checkerboard=0.0, *, takeda="images"):
        lat = channel.lattice
        self.channel = channel
        self.y = lat.y_rows
        self.kappa = np.empty((0, 0))
        if takeda == "integral":
            self.kappa = np.ascontiguousarray(np.vstack(takeda_row_coefficients(channel)))
        sign = np.where(np.arange(lat.ny) % 2 == 0, 1.0, -1.0)
        self.u = np.ascontiguousarray(np.asarray(u_rows, dtype=float) + checkerboard * sign)
        self.s = np.zeros(lat.ny)
        self.s_wall = np.zeros(2)
        ffp_y = channel.ffp.y
        self.ffp_depth = np.unique(-ffp_y[ffp_y < 0])        # depths of the FFP rows (both walls)

    def kinetic_energy(self) -> float:
        lat = self.channel.lattice
        return 0.5 * lat.volume * lat.nx * float(np.sum(self.u * self.u))

    def advance(self, steps, uw, nu, G, dt, e0, tol, nc, energy, offset):
        ch = self.channel
        return run_rows(self.u, self.s, self.y, self.s_wall, self.ffp_depth, self.kappa, ch.geometry, ch.pair,
                        ch.walls(*uw), time_step(nu, G, dt), stop_rule(steps, e0, tol, nc), ch.lattice.nx,
                        energy, offset)

    def row_velocity(self) -> np.ndarray:
        return self.u.copy()

    def row_spread(self) -> float:
        return 0.0

    def laplacian(self, uw):
        """(L u)_j of every row and the two wall fluxes at the current state."""
        ch = self.channel
        out, flux = np.empty(ch.lattice.ny), np.zeros(2)
        row_laplacian(self.u, self.s, self.y, ch.geometry, ch.pair, ch.walls(*uw), self.s_wall, self.ffp_depth,
                      self.kappa, out, flux)
        return out, flux

    def wall_flux(self, uw):
        lat = self.channel.lattice
        return self.laplacian(uw)[1] * (lat.nx * lat.volume)

    def describe(self, index) -> str:
        return f"lattice row {index} at y = {self.y[index]:.6g}"
