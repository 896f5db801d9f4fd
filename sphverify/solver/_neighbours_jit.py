"""Compiled cell-linked lists for the x-periodic channel (no formulas here).

Sources (fluid and wall particles) are sorted by cell with a counting sort, so
that the candidates of each cell sit contiguously in memory; a cell's 3 x 3
neighbourhood wraps periodically in x and is open in y.
"""
import numpy as np
from .._jit import njit


@njit(error_model="numpy")
def cell_of(x, y, xmin, ymin, wx, wy, ncx, ncy):
    """Cell index (row-major, cx fastest) of the point (x, y), clamped into the grid."""
    cx = int((x - xmin) / wx)
    cy = int((y - ymin) / wy)
    cx = min(max(cx, 0), ncx - 1)
    cy = min(max(cy, 0), ncy - 1)
    return cy * ncx + cx


@njit(error_model="numpy")
def wrapped_cell(cx, cy, ncx, ncy, L):
    """``(cell, shift)`` of cell column `cx`, row `cy`: cx wrapped periodically into 0..ncx-1.

    ``shift`` is the x offset of the periodic image (-L, 0 or +L) to add to the cell's
    sources; ``cell`` is -1 when row `cy` lies outside the grid (y is open).
    """
    if cy < 0 or cy >= ncy:
        return -1, 0.0
    shift = 0.0
    if cx < 0:
        cx += ncx
        shift = -L
    elif cx >= ncx:
        cx -= ncx
        shift = L
    return cy * ncx + cx, shift


@njit(error_model="numpy")
def sort_into_cells(sx, sy, xmin, ymin, wx, wy, ncx, ncy):
    """Counting sort of the sources by cell.

    Returns ``(order, start)``: ``order[p]`` is the source at sorted position p
    and the sources of cell c are the sorted positions ``start[c]:start[c + 1]``.
    """
    n = sx.size
    nc = ncx * ncy
    cell = np.empty(n, dtype=np.int64)
    count = np.zeros(nc + 1, dtype=np.int64)
    for p in range(n):
        c = cell_of(sx[p], sy[p], xmin, ymin, wx, wy, ncx, ncy)
        cell[p] = c
        count[c + 1] += 1
    for c in range(nc):
        count[c + 1] += count[c]
    start = count.copy()
    fill = count[:nc].copy()
    order = np.empty(n, dtype=np.int64)
    for p in range(n):
        c = cell[p]
        order[fill[c]] = p
        fill[c] += 1
    return order, start


@njit(error_model="numpy")
def sort_into_strips(sx, sy, xmin, ymin, wx, wy, ncx, ncy, m, L):
    """Counting sort by cell, with m halo columns copied (shifted by -L / +L) at each end of every row.

    The extended grid has ``ncx + 2 m`` columns; column e holds the sources of
    cell column ``(e - m) mod ncx``, shifted by -L (e < m), 0, or +L
    (e >= m + ncx). So the candidates of the cell columns cx - m .. cx + m of
    one row are the one contiguous range ``start[row + e - m]:start[row + e + m + 1]``
    (``row = cy (ncx + 2m)``, e = cx + m), with no wrap test in the pair loop.

    Returns ``(src, shift, start)``: extended position k holds source
    ``src[k]`` at x + ``shift[k]``; extended cell c holds positions
    ``start[c]:start[c + 1]``.
    """
    order, cstart = sort_into_cells(sx, sy, xmin, ymin, wx, wy, ncx, ncy)
    ne = ncx + 2 * m
    start = np.empty(ncy * ne + 1, dtype=np.int64)
    n = 0
    for cy in range(ncy):
        for e in range(ne):
            cx = (e - m) % ncx
            start[cy * ne + e] = n
            n += cstart[cy * ncx + cx + 1] - cstart[cy * ncx + cx]
    start[ncy * ne] = n
    src = np.empty(n, dtype=np.int64)
    shift = np.zeros(n)
    k = 0
    for cy in range(ncy):
        for e in range(ne):
            cx = (e - m) % ncx
            s = 0.0
            if e < m:
                s = -L
            elif e >= m + ncx:
                s = L
            for p in range(cstart[cy * ncx + cx], cstart[cy * ncx + cx + 1]):
                src[k] = order[p]
                shift[k] = s
                k += 1
    return src, shift, start
