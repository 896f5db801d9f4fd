"""Compiled evaluation of the viscous accelerations and the explicit time loop.

One evaluation: the neighbour structure (:func:`build_neighbours`: the wall
sources of the current heights, fluid and wall sources sorted into strips
with periodic halo columns), the current x and u gathered into it
(:func:`gather`), and the halved pair loop (``_viscous_jit.laplacian_halved``).

:func:`run_plan` runs only the parts a scene needs, each switchable by its
``plan`` (``PLAN_*``) so that it can be measured against not skipping:
the wall loop of fluid particles whose support reaches no wall, the body-force
add, the particle and wall-particle position updates, and the neighbour
rebuild (a Verlet-style reuse of the structure while no interacting pair has
moved by more than the cells' x skin relative to each other).
"""
import math

import numpy as np
from numba import njit

from ..walls._jit import FFP
from ._neighbours_jit import sort_into_cells, sort_into_strips
from ._viscous_jit import STRIP_M, laplacian_halved, laplacian_sources
from ._walls_jit import build_sources, source_x_u, wall_sources

#: Entries of the ``plan`` array of :func:`run_plan` (all floats; flags are 0 or 1).
#: FAR_WALLS: skip the wall loop of fluid particles whose support reaches no wall;
#: BODY_FORCE: add G; MOVE: update the fluid positions; MOVE_WALLS: update the FFP positions;
#: CELLS_X: 0 rebuilds the neighbours every step, n > 0 keeps them on n x cells of width L / n
#: (>= the interaction radius + the skin) until the skin is used up.
PLAN_FAR_WALLS, PLAN_BODY_FORCE, PLAN_MOVE, PLAN_MOVE_WALLS, PLAN_CELLS_X = range(5)
PLAN_SIZE = 5
#: Counters of the ``stats`` array (int64) of :func:`run_plan`, accumulated over calls: neighbour
#: builds, steps, fluid particles that ran the wall loop (summed over evaluations), wall and fluid
#: candidates they evaluated, the longest run of steps on one build.
STAT_BUILDS, STAT_STEPS, STAT_WALL_PARTICLES, STAT_WALL_CANDIDATES, STAT_FLUID_CANDIDATES, STAT_LONGEST = range(6)
STAT_SIZE = 6
#: The pair test of the reuse criterion bins the sources in heights of reach / SHIFT_BINS:
#: it checks all sources within SHIFT_BINS + 1 bins (at most 1.25 interaction radii apart).
SHIFT_BINS = 4


@njit(error_model="numpy")
def default_plan():
    """Everything on (the far-wall skip too: its results are equal), neighbours rebuilt every step."""
    plan = np.zeros(PLAN_SIZE)
    plan[PLAN_FAR_WALLS] = 1.0
    plan[PLAN_BODY_FORCE] = 1.0
    plan[PLAN_MOVE] = 1.0
    plan[PLAN_MOVE_WALLS] = 1.0
    return plan


@njit(error_model="numpy")
def build_neighbours(wall_code, fx, fy, ffp_x, ffp_y, ffp_kind, geom, ncx_cells):
    """The neighbour structure of the current state on ``ncx_cells`` x cells of width L / ncx_cells.

    Cells are split into STRIP_M strips each way (``sort_into_strips``, halo
    columns shifted by -L / +L); rows are ``geom``'s (height >= the
    interaction radius). Returns ``(fsrc, fshift, fstart, Y, wpar, wshift,
    wstart, WY, WD, WK, sncx, sncy, parent, wkind, wy)``: the fluid extended
    positions (source, shift, cell starts, heights), the wall ones (parent in
    the sense of ``_walls_jit.wall_sources``, shift, starts, height, distance
    beyond the wall, kind), the strip grid size, and the wall sources in
    their own order (parent, kind, height).
    """
    L, B, reach = geom[0], geom[1], geom[2]
    xmin, ymin, wy = geom[4], geom[5], geom[7]
    ncy = int(geom[9])
    m = STRIP_M
    sw, sh, sncx, sncy = L / ncx_cells / m, wy / m, ncx_cells * m, ncy * m
    parent, wkind, wys, wds = wall_sources(wall_code, fy, B, reach, ffp_y, ffp_kind)
    wxs = np.empty(parent.size)
    for k in range(parent.size):
        wxs[k] = source_x_u(wall_code, fx, fx, ffp_x, parent, wkind, 0.0, 0.0, k)[0]
    fsrc, fshift, fstart = sort_into_strips(fx, fy, xmin, ymin, sw, sh, sncx, sncy, m, L)
    wsrc, wshift, wstart = sort_into_strips(wxs, wys, xmin, ymin, sw, sh, sncx, sncy, m, L)
    return (fsrc, fshift, fstart, fy[fsrc], parent[wsrc], wshift, wstart, wys[wsrc], wds[wsrc], wkind[wsrc],
            sncx, sncy, parent, wkind, wys)


@njit(error_model="numpy")
def gather(wall_code, fx, fu, ffp_x, fwrap, wwrap, fsrc, fshift, wpar, wshift, WK, uw_bottom, uw_top,
           X, U, WX, WU):
    """Current x and u of the extended positions of :func:`build_neighbours`.

    ``fwrap`` / ``wwrap`` are the periodic jumps (multiples of L) each fluid /
    FFP particle took since the build, undone so that x stays continuous
    across the periodic boundary (zero when the structure is fresh).
    """
    for k in range(fsrc.size):
        a = fsrc[k]
        X[k] = fx[a] + (fshift[k] + fwrap[a])
        U[k] = fu[a]
    pw = wwrap if wall_code == FFP else fwrap
    for k in range(wpar.size):
        x, u = source_x_u(wall_code, fx, fu, ffp_x, wpar, WK, uw_bottom, uw_top, k)
        WX[k] = x + (wshift[k] + pw[wpar[k]])
        WU[k] = u


@njit(error_model="numpy")
def shift_bins(y, ymin, reach, nbins):
    """Bin of each height for :func:`relative_shift`: heights of reach / SHIFT_BINS from ymin, clamped."""
    hb = reach / SHIFT_BINS * (1.0 + 1e-9)
    b = np.empty(y.size, dtype=np.int64)
    for a in range(y.size):
        b[a] = min(max(int((y[a] - ymin) / hb), 0), nbins - 1)
    return b


@njit(error_model="numpy")
def relative_shift(fbin, disp, wbin, parent, wkind, wall_code, dwall, lo, hi):
    """Largest relative x displacement since the build among sources that may interact.

    Sources (fluid: bin ``fbin``, displacement ``disp``; wall: bin ``wbin``,
    the displacement of its parent, or ``dwall[kind - 1]`` for FFP) are binned
    by :func:`shift_bins` in heights of reach / SHIFT_BINS; any two less than
    an interaction radius apart in y lie within SHIFT_BINS + 1 consecutive
    bins, so the largest max - min of the displacements over such windows
    bounds the change of every interacting pair's x separation. Heights never
    change here (no vertical motion: the bins are computed once), so only x
    displacements count, and a rigid translation of all particles (or of a
    whole neighbourhood) counts as none: in a shear flow only the shear across
    one window uses up the skin. ``lo``, ``hi`` are work arrays of the bin count.
    """
    nbins = lo.size
    lo[:] = np.inf
    hi[:] = -np.inf
    for a in range(fbin.size):
        b = fbin[a]
        lo[b] = min(lo[b], disp[a])
        hi[b] = max(hi[b], disp[a])
    for k in range(wbin.size):
        d = dwall[wkind[k] - 1] if wall_code == FFP else disp[parent[k]]
        b = wbin[k]
        lo[b] = min(lo[b], d)
        hi[b] = max(hi[b], d)
    worst = 0.0
    for i in range(nbins):
        wlo, whi = np.inf, -np.inf
        for j in range(i, min(i + SHIFT_BINS + 1, nbins)):
            wlo = min(wlo, lo[j])
            whi = max(whi, hi[j])
        if whi >= wlo:
            worst = max(worst, whi - wlo)
    return worst


@njit(error_model="numpy")
def _halved(nbr, X, U, WX, WU, geom, consts, uw_bottom, uw_top, out, wall_flux, skip_far_walls, work):
    """``laplacian_halved`` on the structure ``nbr`` of :func:`build_neighbours` with gathered X, U, WX, WU."""
    B, r2_open, h, vol = geom[1], geom[3], geom[10], geom[11]
    kcode, ocode, wall_code = int(consts[0]), int(consts[1]), int(consts[2])
    fscale, c, eta2 = consts[3], consts[4], consts[5]
    fsrc, fstart, Y, wstart, WY, WD, WK, sncx, sncy = nbr[0], nbr[2], nbr[3], nbr[6], nbr[7], nbr[8], nbr[9], \
        nbr[10], nbr[11]
    wall_flux[0] = 0.0
    wall_flux[1] = 0.0
    laplacian_halved(X, Y, U, fsrc, fstart, WX, WY, WU, WD, WK, wstart, sncx, sncy, STRIP_M, B, h, r2_open,
                     kcode, ocode, fscale, c, vol, eta2, wall_code, uw_bottom, uw_top, out, wall_flux,
                     skip_far_walls, work)


@njit(error_model="numpy")
def evaluate(fx, fy, fu, ffp_x, ffp_y, ffp_kind, geom, consts, uw_bottom, uw_top, out, wall_flux,
             skip_far_walls=True):
    """(L u)_a for every fluid particle at the current state (``laplacian_halved``).

    Regenerates the wall sources, sorts fluid and wall sources separately into
    cells STRIP_M times finer than the grid of ``geom`` (with periodic halo
    columns, ``sort_into_strips``) and visits each fluid pair once; with
    ``skip_far_walls`` the particles whose support reaches no wall skip the
    wall loop (equal results).

    ``geom`` = (L, B, reach, r2_open, xmin, ymin, wx, wy, ncx, ncy, h, vol) and
    ``consts`` = (kcode, ocode, wall_code, fscale, c, eta2), as floats.
    """
    wall_code = int(consts[2])
    nbr = build_neighbours(wall_code, fx, fy, ffp_x, ffp_y, ffp_kind, geom, int(geom[8]))
    X, U = np.empty(nbr[0].size), np.empty(nbr[0].size)
    WX, WU = np.empty(nbr[4].size), np.empty(nbr[4].size)
    gather(wall_code, fx, fu, ffp_x, np.zeros(fx.size), np.zeros(ffp_x.size), nbr[0], nbr[1], nbr[4], nbr[5],
           nbr[9], uw_bottom, uw_top, X, U, WX, WU)
    _halved(nbr, X, U, WX, WU, geom, consts, uw_bottom, uw_top, out, wall_flux, skip_far_walls,
            np.zeros(3, dtype=np.int64))


@njit(error_model="numpy")
def evaluate_reference(fx, fy, fu, ffp_x, ffp_y, ffp_kind, geom, consts, uw_bottom, uw_top, out, wall_flux):
    """As :func:`evaluate` with the one-sided loop over all sources (the serial reference path)."""
    L, B, reach, r2_open = geom[0], geom[1], geom[2], geom[3]
    xmin, ymin, wx, wy = geom[4], geom[5], geom[6], geom[7]
    ncx, ncy, h, vol = int(geom[8]), int(geom[9]), geom[10], geom[11]
    kcode, ocode, wall_code = int(consts[0]), int(consts[1]), int(consts[2])
    fscale, c, eta2 = consts[3], consts[4], consts[5]
    sx, sy, su, sd, kind = build_sources(wall_code, fx, fy, fu, B, reach, ffp_x, ffp_y, ffp_kind,
                                         uw_bottom, uw_top)
    order, start = sort_into_cells(sx, sy, xmin, ymin, wx, wy, ncx, ncy)
    wall_flux[0] = 0.0
    wall_flux[1] = 0.0
    laplacian_sources(fx.size, sx[order], sy[order], su[order], sd[order], kind[order], order, start,
                      ncx, ncy, wx, wy, xmin, ymin, L, B, h, r2_open, kcode, ocode, fscale, c, vol, eta2,
                      wall_code, uw_bottom, uw_top, out, wall_flux)


@njit(error_model="numpy")
def wrap(x, xmin, L):
    """x mapped into [xmin, xmin + L)."""
    return x - L * np.floor((x - xmin) / L)


@njit(error_model="numpy")
def run(fx, fy, fu, ffp_x, ffp_y, ffp_kind, geom, consts, uw_bottom, uw_top, nu, G, dt,
        max_steps, e0, tol, nc, energy, offset):
    """:func:`run_plan` with :func:`default_plan` (every part run, neighbours rebuilt every step)."""
    return run_plan(fx, fy, fu, ffp_x, ffp_y, ffp_kind, geom, consts, uw_bottom, uw_top, nu, G, dt,
                    max_steps, e0, tol, nc, energy, offset, default_plan(), np.zeros(STAT_SIZE, dtype=np.int64))


@njit(error_model="numpy")
def run_plan(fx, fy, fu, ffp_x, ffp_y, ffp_kind, geom, consts, uw_bottom, uw_top, nu, G, dt,
             max_steps, e0, tol, nc, energy, offset, plan, stats):
    r"""Explicit steps :math:`u^{n+1} = u^n + dt\,(\nu L u^n + G)`, :math:`x^{n+1} = x^n + dt\,u^{n+1}`.

    Updates ``fx, fu, ffp_x`` in place and stores :math:`E_k` after step n in
    ``energy[offset + n]`` (``energy[offset]`` holds the energy of the initial
    state). With ``tol > 0`` it stops after the step with global index
    g = offset + n >= nc once :math:`|E^g - E^{g-nc}|/E_0 < tol`. Returns
    ``(steps, bad_step, bad_particle, stopped)``; ``bad_step = -1`` unless a
    non-finite acceleration or velocity appeared (then the state is that
    before the step).

    ``plan`` (``PLAN_*``) says which parts run; a part switched off must be
    one whose effect is nil for the scene (no body force: G = 0; particles or
    walls at rest), which the caller checks (``Channel.plan``). With
    ``plan[PLAN_CELLS_X] = n > 0`` the neighbour structure is built on n x
    cells of width L / n and kept while :func:`relative_shift` stays below
    the skin L / n - (interaction radius): every pair interacting now was then
    in the structure. Heights never change (the solver has no vertical
    motion), so the skin is needed in x only. ``stats`` (``STAT_*``, int64)
    accumulates the counters.
    """
    nf = fx.size
    L, xmin, ymin, vol, reach = geom[0], geom[4], geom[5], geom[11], geom[2]
    wall_code = int(consts[2])
    skip_far = plan[PLAN_FAR_WALLS] != 0.0
    add_g = plan[PLAN_BODY_FORCE] != 0.0
    move = plan[PLAN_MOVE] != 0.0
    move_walls = plan[PLAN_MOVE_WALLS] != 0.0
    ncx_cells = int(plan[PLAN_CELLS_X])
    reuse = ncx_cells > 0
    if not reuse:
        ncx_cells = int(geom[8])
    # the x slack of the cells beyond the interaction radius, less a margin for the rounding of disp
    skin = (L / ncx_cells - math.sqrt(geom[3])) * (1.0 - 1e-6)
    acc = np.empty(nf)
    flux = np.zeros(2)
    work = np.zeros(3, dtype=np.int64)
    fwrap = np.zeros(nf)
    wwrap = np.zeros(ffp_x.size)
    disp = np.zeros(nf)
    dwall = np.zeros(2)
    nbr = build_neighbours(wall_code, fx, fy, ffp_x, ffp_y, ffp_kind, geom, ncx_cells)
    stats[STAT_BUILDS] += 1
    # the wall sources (nbr[12:15]) and all heights stay as built: bin them once
    nbins = int(geom[9] * geom[7] / (reach / SHIFT_BINS * (1.0 + 1e-9))) + 1
    fbin = shift_bins(fy, ymin, reach, nbins)
    wbin = shift_bins(nbr[14], ymin, reach, nbins)
    lo, hi = np.empty(nbins), np.empty(nbins)
    age = 0
    X, U = np.empty(nbr[0].size), np.empty(nbr[0].size)
    WX, WU = np.empty(nbr[4].size), np.empty(nbr[4].size)
    for n in range(1, max_steps + 1):
        if n > 1 and (not reuse or relative_shift(fbin, disp, wbin, nbr[12], nbr[13], wall_code, dwall,
                                                  lo, hi) >= skin):
            nbr = build_neighbours(wall_code, fx, fy, ffp_x, ffp_y, ffp_kind, geom, ncx_cells)
            stats[STAT_BUILDS] += 1
            age = 0
            fwrap[:] = 0.0
            wwrap[:] = 0.0
            disp[:] = 0.0
            dwall[:] = 0.0
            X, U = np.empty(nbr[0].size), np.empty(nbr[0].size)
            WX, WU = np.empty(nbr[4].size), np.empty(nbr[4].size)
        age += 1
        stats[STAT_LONGEST] = max(stats[STAT_LONGEST], age)
        gather(wall_code, fx, fu, ffp_x, fwrap, wwrap, nbr[0], nbr[1], nbr[4], nbr[5], nbr[9],
               uw_bottom, uw_top, X, U, WX, WU)
        _halved(nbr, X, U, WX, WU, geom, consts, uw_bottom, uw_top, acc, flux, skip_far, work)
        if add_g:
            for a in range(nf):
                acc[a] = fu[a] + dt * (nu * acc[a] + G)
        else:
            for a in range(nf):
                acc[a] = fu[a] + dt * (nu * acc[a])
        for a in range(nf):
            if not np.isfinite(acc[a]):
                return n - 1, n, a, False
        ek = 0.0
        for a in range(nf):
            fu[a] = acc[a]
            ek += fu[a] * fu[a]
        if move:
            for a in range(nf):
                xn = fx[a] + dt * fu[a]
                jump = L * np.floor((xn - xmin) / L)       # as wrap(); kept to undo it in gather
                fx[a] = xn - jump
                fwrap[a] += jump
                disp[a] += dt * fu[a]
        if move_walls:
            for k in range(ffp_x.size):
                uw = uw_bottom if ffp_kind[k] == 1 else uw_top
                xn = ffp_x[k] + dt * uw
                jump = L * np.floor((xn - xmin) / L)
                ffp_x[k] = xn - jump
                wwrap[k] += jump
            dwall[0] += dt * uw_bottom
            dwall[1] += dt * uw_top
        stats[STAT_STEPS] += 1
        g = offset + n
        energy[g] = 0.5 * vol * ek
        if tol > 0.0 and g >= nc and abs(energy[g] - energy[g - nc]) < tol * e0:
            stats[STAT_WALL_PARTICLES] += work[0]
            stats[STAT_WALL_CANDIDATES] += work[1]
            stats[STAT_FLUID_CANDIDATES] += work[2]
            return n, -1, -1, True
    stats[STAT_WALL_PARTICLES] += work[0]
    stats[STAT_WALL_CANDIDATES] += work[1]
    stats[STAT_FLUID_CANDIDATES] += work[2]
    return max_steps, -1, -1, False
