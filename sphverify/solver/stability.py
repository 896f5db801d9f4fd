r"""Stability bound of the explicit viscous step on the unsheared channel lattice.

The step :math:`u^{n+1} = (I + \nu\,dt\,\mathsf L)u^n` is stable iff
:math:`\nu\,dt\,|\lambda| \le 2` for every eigenvalue :math:`\lambda \le 0` of the
discrete operator :math:`\mathsf L` (fluid particles plus the wall model's
sources). On the unsheared lattice :math:`\mathsf L` commutes with x-translations
by dx, so it splits into Fourier modes :math:`e^{i k_x x}\phi_a` with
:math:`k_x = 2\pi k/L`, k = 0..nx/2, each an ny x ny real symmetric matrix

.. math:: \mathsf L(k_x)_{ab} = cV\Bigl[\delta_{ab}\sum_{s} w_{as}\,\theta_s
          - \sum_{m} w(m\,dx, y_a - y_b)\cos(k_x m\,dx)
          + \sigma\sum_{m} w(m\,dx, y_a + y_b)\cos(k_x m\,dx) + \dots\Bigr],

where w is the pair weight of ``_viscous_jit.pair_weight``, :math:`\sigma = 1` for
the ASM ghosts (they carry :math:`-u_b`), 0 for U0M/FFP (constant :math:`U_w`),
and Takeda's imaginary particle at depth d seen by a adds
:math:`(1 + d/d_a)\,w` to the diagonal only (it carries :math:`-(d/d_a)u_a`).
With :math:`dt = C h^2/\nu` the bound is :math:`C_{max} = 2/(h^2\max|\lambda|)`.

The :math:`k_x = 0` block alone acts on row-uniform velocities: its bound
(``dt_factor_rows``) is the von Neumann estimate of the row-reduced solver,
which cannot see modes that vary along x. The bound of every k_x is returned
as well (``kx_all``, ``dt_factor_kx``): for MCGVT the critical mode is not a row mode.

Once the lattice shears (row j displaced by :math:`s_j` along x) it still commutes
with translations by dx, so the same split holds with complex Hermitian blocks
:math:`\mathsf L(k_x)_{ab} = \sum_{p \in \mathrm{row}\ a}\mathsf L_{p q_b}
e^{-ik_x(x_p - x_{q_b})}` for one particle :math:`q_b` of each row b. On a sheared
lattice :func:`stability_bound` (``row_shift=...``) takes these columns from the
particle solver's own ``evaluate`` applied to one unit impulse per row (walls at
rest, so the step is linear), not from the weight table; on the unsheared lattice
both ways agree to rounding. As L is symmetric, the step matrix is symmetric and
the 2-norm of every step is its spectral radius: C below the minimum over the
configurations a run visits is stable whatever the order of those configurations.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from .._jit import njit
from .._validate import choice
from ..errors import InputError
from ..walls._jit import GP_ASM, TAKEDA
from ._viscous_jit import pair_weight_of

__all__ = ["StabilityBound", "stability_bound", "row_stability_bound", "shear_shifts",
           "bulk_laplacian_of_quadratic"]


@dataclass(frozen=True)
class StabilityBound:
    r"""Largest stable ``dt_factor`` C (dt = C h^2 / nu) and where it is attained.

    Attributes
    ----------
    dt_factor_max : float
        The bound over all x-wavenumbers, :math:`2/(h^2\max|\lambda|)`.
    lambda_max_h2 : float
        :math:`h^2\max|\lambda|`.
    kx : float
        Wavenumber of the critical mode.
    row : int
        Lattice row where the critical eigenvector peaks.
    dt_factor_rows : float
        The bound of the k_x = 0 block alone (row modes): the row-reduced solver's.
    kx_all : tuple of float
        :math:`k_x = 2\pi k/L`, k = 0 .. nx/2.
    dt_factor_kx : tuple of float
        The bound of each block, in the order of ``kx_all``.
    """

    dt_factor_max: float
    lambda_max_h2: float
    kx: float
    row: int
    dt_factor_rows: float = math.nan
    kx_all: tuple = ()
    dt_factor_kx: tuple = ()

    def as_dict(self) -> dict:
        """JSON-ready fields (floats and lists)."""
        return {"dt_factor_max": float(self.dt_factor_max), "lambda_max_h2": float(self.lambda_max_h2),
                "kx": float(self.kx), "row": int(self.row), "dt_factor_rows": float(self.dt_factor_rows),
                "kx_all": [float(k) for k in self.kx_all],
                "dt_factor_kx": [float(c) for c in self.dt_factor_kx]}


@njit(error_model="numpy")
def _weight_table(pair, dx, n_max, m_max):
    """T[n, m + m_max] = w(m dx, n dx) for 0 <= n <= n_max, |m| <= m_max (0 at r = 0 or beyond reach).

    `pair` is the ``_records.PairModel`` of the channel.
    """
    r2_open = pair.r2_open
    t = np.zeros((n_max + 1, 2 * m_max + 1))
    for n in range(n_max + 1):
        for m in range(-m_max, m_max + 1):
            dxp = m * dx
            dyp = n * dx
            r2 = dxp * dxp + dyp * dyp
            if r2 > 0.0 and r2 < r2_open:
                t[n, m + m_max] = pair_weight_of(pair, dxp, r2)
    return t


def stability_bound(channel, *, row_shift=None, wall_shift=(0.0, 0.0), method=None) -> StabilityBound:
    """The bound for the lattice, operator, kernel, wall model and eta2 of a ``Channel``.

    Parameters
    ----------
    channel : Channel
        The lattice, models and eta2 (``sphverify.solver.discrete.Channel``).
    row_shift : array_like, optional
        Shape (ny,): x displacement :math:`s_j` of each lattice row (a sheared lattice,
        ghosts and Takeda images following their rows). Default: unsheared.
    wall_shift : (float, float)
        x displacement of the bottom and top FFP rows (they move with their walls).
    method : {"table", "probe"}, optional
        ``table``: the blocks from the tabulated pair weight (unsheared lattice only);
        ``probe``: the columns from the solver's ``evaluate`` applied to one impulse
        per row (any shifts). Default: ``table`` without shifts, else ``probe``.

    Returns
    -------
    StabilityBound

    Raises
    ------
    InputError
        `method` unknown, ``table`` with shifts, or `row_shift` of the wrong shape.
    """
    sheared = row_shift is not None or any(float(s) != 0.0 for s in wall_shift)
    if method is None:
        method = "probe" if sheared else "table"
    choice("method", method, ("table", "probe"))
    if method == "table" and sheared:
        raise InputError("`method` 'table' is for the unsheared lattice; use 'probe' with shifts")
    lat = channel.lattice
    if method == "table":
        blocks = _table_blocks(channel)
    else:
        shift = np.zeros(lat.ny) if row_shift is None else np.asarray(row_shift, dtype=float)
        if shift.shape != (lat.ny,):
            raise InputError(f"`row_shift` must have shape ({lat.ny},), got {shift.shape}")
        blocks = _probe_blocks(channel, shift, wall_shift)
    return _bound_of_blocks(blocks, lat)


def _table_blocks(channel):
    """(kx, matrix) per x-wavenumber from the tabulated pair weight (the unsheared lattice)."""
    lat = channel.lattice
    wall_code, c = channel.wall.code, channel.pair.prefactor
    ny, nx, dx = lat.ny, lat.nx, lat.dx
    m_max = int(math.floor(lat.reach / dx))
    n_max = 2 * ny + m_max + 1
    table = _weight_table(channel.pair, dx, n_max, m_max)
    a = np.arange(ny)[:, None]
    b = np.arange(ny)[None, :]
    m = np.arange(-m_max, m_max + 1)
    fluid = table[np.abs(a - b)]                     # (ny, ny, 2M+1): offsets y_a - y_b
    ghost_bottom = table[a + b + 1]                  # mirror of b below y = 0: y_a + y_b
    ghost_top = table[2 * ny - a - b - 1]            # mirror of b above y = B
    ya = (np.arange(ny) + 0.5) * dx
    diag = fluid.sum(axis=(1, 2))
    s0_b, s0_t = ghost_bottom.sum(axis=2), ghost_top.sum(axis=2)
    if wall_code == TAKEDA:
        d_b = (np.arange(ny) + 0.5) * dx             # depth of the image of row b
        diag = diag + (s0_b * (1.0 + d_b[None, :] / ya[:, None])).sum(axis=1) \
            + (s0_t * (1.0 + d_b[::-1][None, :] / ya[::-1][:, None])).sum(axis=1)
    else:
        diag = diag + s0_b.sum(axis=1) + s0_t.sum(axis=1)
    for k in range(nx // 2 + 1):          # one small eigenproblem per x-wavenumber
        kx = 2.0 * math.pi * k / lat.L
        cosm = np.cos(kx * m * dx)
        mat = -(fluid @ cosm)
        if wall_code == GP_ASM:
            mat = mat + ghost_bottom @ cosm + ghost_top @ cosm
        mat[np.diag_indices(ny)] += diag
        yield kx, c * lat.volume * mat


def _probe_blocks(channel, shift, wall_shift):
    """(kx, matrix) per x-wavenumber from unit impulses through the particle solver's ``evaluate``."""
    lat = channel.lattice
    ny, nx = lat.ny, lat.nx
    x0, _, row = lat.fluid()
    x = x0 + shift[row]
    x = x - lat.L * np.floor((x + 0.5 * lat.L) / lat.L)
    ffp_x, _, kind = channel.ffp
    ffp_x = ffp_x + np.where(kind == 1, wall_shift[0], wall_shift[1]) if ffp_x.size else ffp_x
    ffp_x = ffp_x - lat.L * np.floor((ffp_x + 0.5 * lat.L) / lat.L) if ffp_x.size else ffp_x
    cols = np.empty((ny, ny * nx))                   # cols[b] = L e_(first particle of row b)
    for b in range(ny):                              # ny solver evaluations, walls at rest: linear
        e = np.zeros(x.size)
        e[b * nx] = 1.0
        cols[b] = channel.laplacian(x, e, 0.0, 0.0, ffp_x)[0]
    # separation of particle p from row b's impulse particle; exp(i kx L) = 1, so no wrap is needed
    sep = x[None, :] - x[np.arange(ny) * nx][:, None]             # (ny, n)
    for k in range(nx // 2 + 1):
        kx = 2.0 * math.pi * k / lat.L
        ph = cols * np.exp(-1j * kx * sep)
        # block[a, b] = sum over p in row a of L_{p, q_b} exp(-i kx (x_p - x_q_b))
        mat = -ph.reshape(ny, ny, nx).sum(axis=2).T
        yield kx, mat


def _bound_of_blocks(blocks, lat) -> StabilityBound:
    """C_max of each block and of all: Euler is stable iff |1 + C h^2 lambda| <= 1 for every eigenvalue."""
    kxs, cs = [], []
    best = (0.0, 0.0, 0, math.inf)
    for kx, mat in blocks:
        # the blocks are Hermitian (L is symmetric); symmetrise the rounding of the probed ones
        herm = 0.5 * (mat + mat.conj().T)
        lam, vec = np.linalg.eigh(herm)
        i = int(np.argmax(np.abs(lam)))
        lam_h2 = abs(lam[i]) * lat.h**2
        c_k = 2.0 / lam_h2 if lam_h2 > 0 else math.inf
        kxs.append(float(kx))
        cs.append(float(c_k))
        if c_k < best[3]:
            best = (lam_h2, float(kx), int(np.argmax(np.abs(vec[:, i]))), c_k)
    return StabilityBound(dt_factor_max=float(best[3]), lambda_max_h2=float(best[0]), kx=best[1], row=best[2],
                          dt_factor_rows=cs[0], kx_all=tuple(kxs), dt_factor_kx=tuple(cs))


def row_stability_bound(channel, *, row_shift=None, wall_shift=(0.0, 0.0)) -> float:
    r"""The bound of the row-reduced solver, from its own row operator (``_rows_jit.row_laplacian``).

    The ny x ny matrix is probed with one unit velocity per row (walls at rest);
    it equals the k_x = 0 block of :func:`stability_bound` (an independent check
    of both codes). Returns :math:`2/(h^2\max|\lambda|)`.
    """
    from .state import RowState

    lat = channel.lattice
    st = RowState(channel, np.zeros(lat.ny))
    if row_shift is not None:
        st.s[:] = np.asarray(row_shift, dtype=float) % lat.dx
    st.s_wall[:] = np.asarray(wall_shift, dtype=float) % lat.dx
    mat = np.empty((lat.ny, lat.ny))
    for b in range(lat.ny):
        st.u[:] = 0.0
        st.u[b] = 1.0
        mat[:, b] = st.laplacian((0.0, 0.0))[0]
    lam = np.linalg.eigvalsh(0.5 * (mat + mat.T))
    return float(2.0 / (np.max(np.abs(lam)) * lat.h**2))


def shear_shifts(channel, u_rows, t, u_walls=(0.0, 0.0)):
    """Row and FFP-wall x displacements after time `t` of rigid row motion at `u_rows` (the frozen profile).

    Returns ``(row_shift, wall_shift)`` for :func:`stability_bound`: :math:`s_j = u_j t`
    and the walls' :math:`U_w t`, each reduced mod dx (the lattice is invariant under dx).
    """
    dx = channel.lattice.dx
    s = np.mod(np.asarray(u_rows, dtype=float) * t, dx)
    return s, tuple(float(np.mod(uw * t, dx)) for uw in u_walls)


def bulk_laplacian_of_quadratic(channel) -> float:
    r"""The discrete operator of `channel` applied to :math:`f = y^2/2` on the infinite lattice.

    .. math:: (Lf)_{bulk} = -\frac{cV}{2}\sum_{(m, n) \ne 0} w(m\,dx, n\,dx)\,(n\,dx)^2

    (the linear part of :math:`f_a - f_b` cancels between opposite offsets). The
    continuous operator gives exactly 1; ``value - 1`` is the bulk bias of the
    operator, kernel, dx/h and eta2, printed next to every kinetic-energy result.
    """
    lat = channel.lattice
    c = channel.pair.prefactor
    m_max = int(math.floor(lat.reach / lat.dx))
    table = _weight_table(channel.pair, lat.dx, m_max, m_max)
    n = np.arange(m_max + 1, dtype=float)
    both = np.where(n > 0, 2.0, 1.0)             # rows +n and -n
    return float(-0.5 * c * lat.volume * np.sum(both[:, None] * (n[:, None] * lat.dx) ** 2 * table))
