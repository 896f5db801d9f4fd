r"""Compiled discrete viscous operators (MVT, MCGVT) on fluid + wall sources.

For fluid particle a with neighbours b (fluid or wall sources) of volume V,

.. math:: (L u)_a = c\sum_b V\,(u_a - \tilde u_b)\,g(\mathbf e_{ab})\,
          \frac{1}{r}\frac{dW}{dr}(r_{ab})\,\frac{r_{ab}^2}{r_{ab}^2 + \eta^2},

with c and g from ``sphverify.operators._jit`` (MVT: c = 2, g = 1; MCGVT:
c = 8, g = e_x^2) and (1/r) dW/dr = sigma_2 / h^4 * w'(q)/q from the kernel's
compiled ``shape_derivative_over_q``. With eta2 = 0 this is the lattice quadrature of the
continuous operator of ``sphverify.laplacian``; eta2 = 0.01 h^2 is the
regularisation of Morris, Fox & Zhu (1997), J. Comput. Phys. 136:214, in
their viscous term (applied here to both operators).

A pair counts only if r^2 < ``r2_open``, the square of the support radius
shrunk by a relative 1e-10: pairs at the support edge (for gaussian3 at
dx/h = 0.5 the lattice offsets with i^2 + j^2 = 36) never count, whatever
the rounding of their coordinates, consistent with the kernel's open support.
"""
import math

import numpy as np
from numba import uint64

from .._jit import njit
from ..kernels._jit import shape_derivative_over_q
from ..kernels.gaussian import Gaussian, Gaussian3, gaussian_dw_over_q_sq
from ..operators._jit import MVT, direction_weight
from ._neighbours_jit import wrapped_cell
from ._walls_jit import BOTTOM, FLUID, seen_velocity

#: Relative shrink of the squared support radius that decides the edge pairs.
EDGE_RTOL = 1e-10

#: Cells of the halved loop are 1/STRIP_M of the interaction radius wide: at dx/h = 0.5
#: a particle meets ~112 candidates for its 54 forward neighbours (162 with STRIP_M = 1).
STRIP_M = 2

#: The vectorised candidate loops start and end on multiples of BLOCK_PAD (candidates
#: outside a particle's range are masked out), so that they never fall back to
#: scalar remainder iterations (LLVM's vector loop here steps 4 lanes, interleaved twice).
BLOCK_PAD = 8

#: x and y of the padding entries of the candidate buffers: beyond every support.
_FAR = 1e100

_G0, _G1 = Gaussian.code, Gaussian3.code


@njit(error_model="numpy")
def is_gaussian(kernel):
    """True for the built-in Gaussian kernels (codes 0, 1 of the record `kernel`), whose loops take
    :func:`gaussian_pair_weight`."""
    code = kernel.code
    return code == _G0 or code == _G1


@njit(error_model="numpy")
def radial_weight(operator_code, dxp, r2, eta2):
    """g(e) r^2/(r^2 + eta2) of one pair at separation (dxp, .), r2 > 0."""
    return direction_weight(operator_code, dxp / math.sqrt(r2)) * (r2 / (r2 + eta2))


@njit(error_model="numpy", inline="always")
def pair_weight(kernel, operator_code, dxp, r2, h, fscale, eta2):
    """g(e) (1/r) dW/dr r^2/(r^2 + eta2) of one pair at separation (dxp, .), r2 > 0; fscale = sigma_2 / h^4.

    `kernel` is the kernel's ``KernelRecord``. Inlined (``inline="always"``, see ``kernels._jit``),
    so that passing the record costs the pair loops nothing.
    """
    return (fscale * shape_derivative_over_q(kernel, math.sqrt(r2) / h)
            * radial_weight(operator_code, dxp, r2, eta2))


@njit(error_model="numpy")
def pair_weight_of(pair, dxp, r2):
    """:func:`pair_weight` with the fields of a ``_records.PairModel`` (loops outside the hot path)."""
    return pair_weight(pair.kernel, pair.operator_code, dxp, r2, pair.h, pair.scale, pair.eta2)


@njit(error_model="numpy")
def gaussian_pair_weight(operator_code, dxp, r2, inv_h2, fscale, eta2, plain):
    """:func:`pair_weight` of the Gaussian kernels (codes 0, 1) for r2 < r2_open, from q^2 = r2 / h^2.

    No square root (none at all with ``plain``: MVT with eta2 = 0, where
    :func:`radial_weight` is exactly 1) and no branch, so that a loop of calls vectorises.
    """
    w = fscale * gaussian_dw_over_q_sq(r2 * inv_h2)
    return w if plain else w * radial_weight(operator_code, dxp, r2, eta2)


@njit(error_model="numpy")
def laplacian_sources(nf, sx, sy, su, sd, kind, order, start, geometry, pair, walls, out, wall_flux):
    """Discrete Laplacian of every fluid particle; sources given in cell order.

    ``sx ... kind`` are the sources permuted by ``order`` (sorted position p holds
    source ``order[p]``; fluid sources are 0..nf-1) on the cell grid of `geometry`
    (a ``_records.ChannelGeometry``); `pair` is the ``PairModel``, `walls` the
    ``WallState``. ``out[a]`` receives (L u)_a for fluid particle a;
    ``wall_flux[0]`` / ``[1]`` the sums over fluid a of the bottom / top wall
    sources' contributions (the wall force per unit mass and viscosity, times V).
    Returns nothing.
    """
    ncx, ncy, L, B, vol = geometry.ncx, geometry.ncy, geometry.L, geometry.B, geometry.volume
    kernel, operator_code, h, fscale = pair.kernel, pair.operator_code, pair.h, pair.scale
    c, eta2, r2_open = pair.prefactor, pair.eta2, pair.r2_open
    wall_code, uw_bottom, uw_top = walls.wall_code, walls.uw_bottom, walls.uw_top
    for c0 in range(ncx * ncy):
        cy0 = c0 // ncx
        cx0 = c0 - cy0 * ncx
        for p in range(start[c0], start[c0 + 1]):
            if kind[p] != FLUID:
                continue
            xa = sx[p]
            ya = sy[p]
            ua = su[p]
            acc = 0.0
            fb = 0.0
            ft = 0.0
            for oy in range(-1, 2):
                for ox in range(-1, 2):
                    cell, shift = wrapped_cell(cx0 + ox, cy0 + oy, ncx, ncy, L)
                    if cell < 0:
                        continue
                    for q in range(start[cell], start[cell + 1]):
                        if q == p:
                            continue
                        dxp = xa - (sx[q] + shift)
                        dyp = ya - sy[q]
                        r2 = dxp * dxp + dyp * dyp
                        if r2 >= r2_open:
                            continue
                        w = pair_weight(kernel, operator_code, dxp, r2, h, fscale, eta2)
                        k = kind[q]
                        if k == FLUID:
                            acc += w * (ua - su[q])
                        elif k == BOTTOM:
                            term = w * (ua - seen_velocity(wall_code, su[q], sd[q], ua, ya, uw_bottom))
                            acc += term
                            fb += term
                        else:
                            term = w * (ua - seen_velocity(wall_code, su[q], sd[q], ua, B - ya, uw_top))
                            acc += term
                            ft += term
            out[order[p]] = c * vol * acc
            wall_flux[0] += c * vol * fb
            wall_flux[1] += c * vol * ft


@njit(error_model="numpy")
def partial_sums(buf, n):
    """buf[0] + ... + buf[n - 1] in four interleaved partial sums."""
    s0 = s1 = s2 = s3 = 0.0
    k = 0
    while k + 4 <= n:
        s0 += buf[k]
        s1 += buf[k + 1]
        s2 += buf[k + 2]
        s3 += buf[k + 3]
        k += 4
    s = (s0 + s1) + (s2 + s3)
    for j in range(k, n):
        s += buf[j]
    return s


@njit(error_model="numpy", inline="always")
def _fluid_candidates(xa, ya, ua, BX, BY, BU, BA, j0, nb, kernel, operator_code, h, inv_h2, r2_open, fscale,
                      eta2, buf):
    """Sum over the buffered candidates j0 <= j < nb of d = w_aj (u_a - u_j); each d is also subtracted from BA[j].

    The Gaussian kernels take a branch-free loop from the multiple of BLOCK_PAD
    below j0 to nb (a multiple of BLOCK_PAD; candidates before j0 and beyond
    the support are computed and masked out) that LLVM vectorises; the other
    kernels a scalar loop calling :func:`pair_weight`. Inlined into its caller, so that the
    kernel record it takes is not reference-counted per particle (``kernels._jit``).
    """
    if is_gaussian(kernel):
        plain = operator_code == MVT and eta2 == 0.0
        k0 = j0 // BLOCK_PAD * BLOCK_PAD
        for k in range(k0, nb):
            j = uint64(k)               # unsigned indices: no wraparound test, so the loop vectorises
            dxp = xa - BX[j]
            dyp = ya - BY[j]
            r2 = dxp * dxp + dyp * dyp
            w = gaussian_pair_weight(operator_code, dxp, min(r2, r2_open), inv_h2, fscale, eta2, plain)
            d = w * (ua - BU[j]) if not r2 >= r2_open and k >= j0 else 0.0    # a NaN r2 stays NaN
            buf[uint64(k - k0)] = d
            BA[j] -= d
        return partial_sums(buf, nb - k0)
    s = 0.0
    for j in range(j0, nb):
        dxp = xa - BX[j]
        dyp = ya - BY[j]
        r2 = dxp * dxp + dyp * dyp
        if not r2 >= r2_open:          # as the reference loop: a NaN r2 reaches the sum
            d = pair_weight(kernel, operator_code, dxp, r2, h, fscale, eta2) * (ua - BU[j])
            s += d
            BA[j] -= d
    return s


@njit(error_model="numpy", inline="always")
def _wall_candidates(xa, ya, ua, BX, BY, BU, BD, BK, nb, kernel, operator_code, h, inv_h2, r2_open, fscale,
                     eta2, wall_code, B, uw_bottom, uw_top, buf, buf2):
    """One-sided sums over the buffered wall sources 0 <= j < nb of w_aj (u_a - seen u_j): (bottom, top).

    As :func:`_fluid_candidates`: a branch-free vectorisable loop for the Gaussian kernels.
    """
    if is_gaussian(kernel):
        plain = operator_code == MVT and eta2 == 0.0
        for k in range(nb):
            j = uint64(k)
            dxp = xa - BX[j]
            dyp = ya - BY[j]
            r2 = dxp * dxp + dyp * dyp
            w = gaussian_pair_weight(operator_code, dxp, min(r2, r2_open), inv_h2, fscale, eta2, plain)
            bottom = BK[j] == BOTTOM
            da = ya if bottom else B - ya
            uw = uw_bottom if bottom else uw_top
            d = w * (ua - seen_velocity(wall_code, BU[j], BD[j], ua, da, uw)) if not r2 >= r2_open else 0.0
            buf[j] = d if bottom else 0.0
            buf2[j] = 0.0 if bottom else d
        return partial_sums(buf, nb), partial_sums(buf2, nb)
    fb = 0.0
    ft = 0.0
    for j in range(nb):
        dxp = xa - BX[j]
        dyp = ya - BY[j]
        r2 = dxp * dxp + dyp * dyp
        if not r2 >= r2_open:
            w = pair_weight(kernel, operator_code, dxp, r2, h, fscale, eta2)
            if BK[j] == BOTTOM:
                fb += w * (ua - seen_velocity(wall_code, BU[j], BD[j], ua, ya, uw_bottom))
            else:
                ft += w * (ua - seen_velocity(wall_code, BU[j], BD[j], ua, B - ya, uw_top))
    return fb, ft


@njit(error_model="numpy")
def reaches_no_wall(ya, B, r2_open):
    """True if no wall source can lie within the support of a fluid particle at height ya.

    Every wall source lies at y <= 0 or y >= B, so its squared distance from
    the particle is at least ya^2 or (B - ya)^2 (also in rounded arithmetic:
    rounding is monotonic); when both reach r2_open, every wall term is an
    exact zero. False for a NaN height (it must reach the sums).
    """
    return ya * ya >= r2_open and (B - ya) * (B - ya) >= r2_open


@njit(error_model="numpy")
def _padded(n):
    return (n + BLOCK_PAD - 1) // BLOCK_PAD * BLOCK_PAD


@njit(error_model="numpy")
def laplacian_halved(nbr, X, U, WX, WU, geometry, pair, walls, out, wall_flux, skip_far_walls, work):
    """As :func:`laplacian_sources`, visiting each fluid-fluid pair once.

    Fluid particles (``X, U`` at the extended positions of
    ``_neighbours_jit.sort_into_strips`` with m = STRIP_M halo columns; heights,
    sources and cell starts from the ``_records.Neighbours`` `nbr`) and wall
    sources (``WX, WU`` and `nbr`'s ``wall_*``, same extended grid) are sorted
    separately; cells are at least reach / m wide, so that a pair's cells are
    at most m columns and m rows apart. A fluid pair is evaluated from the
    lower of its two cell rows, and within a row from the lower position.

    For each cell (row cy, extended column e) the candidates are copied into
    one contiguous buffer: the columns e .. e + m of row cy, then the columns
    e - m .. e + m of each row cy + 1 .. cy + m (each a contiguous range of the
    sorted sources). The candidates of the cell's particle p are then the
    buffer's suffix after p itself. Each term d = w (u_a - u_b) is added to a
    and subtracted from b (the pair weight is symmetric, so the sum is the
    one-sided sum up to rounding); the buffer's accumulators go back to their
    sources and the halo's onto their particles. Wall sources (columns
    e - m .. e + m of rows cy - m .. cy + m) are buffered per cell too and
    summed one-sided. Needs ncx >= 2 m + 1 (distinct wrapped columns).

    With ``skip_far_walls`` a fluid particle whose support cannot reach a
    wall (:func:`reaches_no_wall`) skips the wall-source loop, and a cell of
    such particles does not even buffer its wall sources; without it every
    particle of a cell with wall sources within m cell rows runs the loop
    (its out-of-reach terms are masked to exact zeros, so the results are
    equal). ``work`` (int64, 3) accumulates the fluid particles that ran the
    wall loop, the wall candidates and the fluid candidates they evaluated.
    `geometry` supplies B and the volume, `pair` the pair model, `walls` the wall state.
    """
    Y, src, start = nbr.fluid_y, nbr.fluid_source, nbr.fluid_start
    WY, WD, WK, wstart = nbr.wall_y, nbr.wall_depth, nbr.wall_kind, nbr.wall_start
    ncx, ncy, m = nbr.ncx, nbr.ncy, STRIP_M
    B, vol = geometry.B, geometry.volume
    kernel, operator_code, h, fscale = pair.kernel, pair.operator_code, pair.h, pair.scale
    c, eta2, r2_open = pair.prefactor, pair.eta2, pair.r2_open
    wall_code, uw_bottom, uw_top = walls.wall_code, walls.uw_bottom, walls.uw_top
    ne = ncx + 2 * m
    nf = out.size
    acc_e = np.zeros(X.size)
    inv_h2 = 1.0 / (h * h)
    cv = c * vol
    most = 0
    for cell in range(start.size - 1):
        most = max(most, start[cell + 1] - start[cell])
    wmost = 0
    for cell in range(wstart.size - 1):
        wmost = max(wmost, wstart[cell + 1] - wstart[cell])
    nbuf = _padded((m + 1) * (2 * m + 1) * most)
    BX, BY, BU, BA = np.empty(nbuf), np.empty(nbuf), np.empty(nbuf), np.empty(nbuf)
    nwbuf = _padded((2 * m + 1) ** 2 * wmost)
    WBX, WBY, WBU, WBD = np.empty(nwbuf), np.empty(nwbuf), np.empty(nwbuf), np.empty(nwbuf)
    WBK = np.empty(nwbuf, dtype=WK.dtype)
    buf = np.empty(max(nbuf, nwbuf))
    buf2 = np.empty(nwbuf)
    seg0 = np.empty(m + 1, dtype=np.int64)      # the buffer's source ranges and their offsets in it
    seg1 = np.empty(m + 1, dtype=np.int64)
    for cy0 in range(ncy):
        row0 = cy0 * ne
        for e in range(m, m + ncx):
            p0, p1 = start[row0 + e], start[row0 + e + 1]
            if p1 == p0:
                continue
            nseg = 0
            nb = 0
            for cy in range(cy0, min(cy0 + m + 1, ncy)):
                row = cy * ne
                q0 = p0 if cy == cy0 else start[row + e - m]
                q1 = start[row + e + m + 1]
                seg0[nseg] = q0
                seg1[nseg] = q1
                nseg += 1
                BX[nb:nb + q1 - q0] = X[q0:q1]
                BY[nb:nb + q1 - q0] = Y[q0:q1]
                BU[nb:nb + q1 - q0] = U[q0:q1]
                nb += q1 - q0
            nbp = _padded(nb)
            BX[nb:nbp] = _FAR
            BY[nb:nbp] = _FAR
            BU[nb:nbp] = 0.0
            BA[:nbp] = 0.0
            nw = 0
            cy_end = min(cy0 + m + 1, ncy)
            if skip_far_walls:          # a cell of particles that reach no wall buffers no wall source
                near = False
                for p in range(p0, p1):
                    near = near or not reaches_no_wall(Y[p], B, r2_open)
                if not near:
                    cy_end = 0
            for cy in range(max(cy0 - m, 0), cy_end):
                row = cy * ne
                q0, q1 = wstart[row + e - m], wstart[row + e + m + 1]
                WBX[nw:nw + q1 - q0] = WX[q0:q1]
                WBY[nw:nw + q1 - q0] = WY[q0:q1]
                WBU[nw:nw + q1 - q0] = WU[q0:q1]
                WBD[nw:nw + q1 - q0] = WD[q0:q1]
                WBK[nw:nw + q1 - q0] = WK[q0:q1]
                nw += q1 - q0
            nwp = _padded(nw)
            WBX[nw:nwp] = _FAR
            WBY[nw:nwp] = _FAR
            WBU[nw:nwp] = 0.0
            WBD[nw:nwp] = 0.0
            WBK[nw:nwp] = BOTTOM
            for p in range(p0, p1):
                xa = X[p]
                ya = Y[p]
                ua = U[p]
                s = _fluid_candidates(xa, ya, ua, BX, BY, BU, BA, p - p0 + 1, nbp, kernel, operator_code, h,
                                      inv_h2, r2_open, fscale, eta2, buf)
                work[2] += nb - (p - p0 + 1)
                fb = 0.0
                ft = 0.0
                if nw > 0 and not (skip_far_walls and reaches_no_wall(ya, B, r2_open)):
                    work[0] += 1
                    work[1] += nwp
                    fb, ft = _wall_candidates(xa, ya, ua, WBX, WBY, WBU, WBD, WBK, nwp, kernel, operator_code,
                                              h, inv_h2, r2_open, fscale, eta2, wall_code, B, uw_bottom, uw_top,
                                              buf, buf2)
                acc_e[p] += s + (fb + ft)
                wall_flux[0] += cv * fb
                wall_flux[1] += cv * ft
            nb = 0
            for k in range(nseg):
                q0, q1 = seg0[k], seg1[k]
                acc_e[q0:q1] += BA[nb:nb + q1 - q0]
                nb += q1 - q0
    acc = np.zeros(nf)
    for k in range(start[start.size - 1]):
        acc[src[k]] += acc_e[k]
    for a in range(nf):
        out[a] = cv * acc[a]
