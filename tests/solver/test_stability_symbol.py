"""The bound of ``stability_bound(method="symbol")``: bulk symbol plus a representative wall channel.

References: the eigenvalues of the GP-ASM blocks against the bulk symbol summed here from the
kernel's own (1/r) dW/dr (closed form: ASM's mirror makes the eigenvectors sines); the bound
against the whole channel solved block by block (``method="table"``, a consistency check: both
share the tabulated pair weight) along the h-ladder where the whole channel is computable.
"""
import math

import numpy as np
import pytest

from _independent import bulk_symbol_bound, lattice_weights

from sphverify.errors import InputError
from sphverify.solver import stability
from sphverify.solver.discrete import Channel
from sphverify.solver.stability import _table_blocks, stability_bound

#: Rounding allowed above the whole channel's bound (the two eigen-analyses round differently).
ROUNDING = 1e-12
#: How far below the whole channel's bound the symbol bound may lie: O(1/ny^2), measured
#: <= 9.4e-4 at ny = 40 and <= 2.4e-4 at ny = 80 (MCGVT, the bulk critical).
STRICT = 2e-3


def _symbol(op, kernel_id, h, dx, kx, ty):
    """f(kx dx, ty) = c V sum_{(m, n) != 0} w (1 - cos(kx m dx) cos(n ty)), w from the kernel alone."""
    m, n, cw = lattice_weights(op, kernel_id, dx / h)       # at h = 1: f scales like 1/h^2
    return np.array([np.sum(cw * (1 - np.cos(kx * m * dx) * np.cos(n * t))) * (dx / h) ** 2 / h**2 for t in ty])


@pytest.mark.parametrize("op, kernel", [("mvt", "gaussian3"), ("mcgvt", "wendland-c2")])
def test_asm_block_eigenvalues_are_the_symbol_at_pi_j_over_ny(op, kernel):
    # ASM ghosts carry -u of their mirror image: the block acts on the odd 2B-periodic extension,
    # whose eigenvectors are sin(pi j (a + 1/2) / ny), j = 1 .. ny, with eigenvalue f(kx dx, pi j / ny) <= 0
    ch = Channel("gp-asm", op, kernel, 0.05, 0.5)
    ny, dx = ch.lattice.ny, ch.lattice.dx
    ty = math.pi * np.arange(1, ny + 1) / ny
    for i, (kx, block) in enumerate(_table_blocks(ch)):
        if i % 10:
            continue
        lam = np.linalg.eigvalsh(block)
        np.testing.assert_allclose(lam, np.sort(_symbol(op, kernel, 0.05, dx, kx, ty)), rtol=0,
                                   atol=1e-11 * np.abs(lam).max())


def _check_against_whole(wall, op, kernel, h, dx_over_h):
    ch = Channel(wall, op, kernel, h, dx_over_h)
    assert ch.lattice.ny > stability._rep_rows(ch)            # the representative channel is used
    sym = stability_bound(ch, method="symbol")
    whole = stability_bound(ch, method="table")
    assert sym.kx_all == whole.kx_all
    per_kx = np.array(sym.dt_factor_kx) / np.array(whole.dt_factor_kx)
    assert np.all(per_kx <= 1 + ROUNDING) and np.all(per_kx >= 1 - STRICT)
    assert whole.dt_factor_max * (1 - STRICT) <= sym.dt_factor_max <= whole.dt_factor_max * (1 + ROUNDING)
    assert sym.dt_factor_rows <= whole.dt_factor_rows * (1 + ROUNDING)
    assert sym.lambda_max_h2 == pytest.approx(2.0 / sym.dt_factor_max, rel=1e-14)
    return ch, sym, whole


@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "ffp", "takeda"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
@pytest.mark.parametrize("h", [0.05, 0.04])
def test_consistency_symbol_bound_is_never_above_the_whole_channels(wall, op, h):
    ch, sym, whole = _check_against_whole(wall, op, "gaussian3", h, 0.5)
    if wall == "takeda":          # the critical mode sits at a wall: the representative channel holds it
        assert sym.dt_factor_max == pytest.approx(whole.dt_factor_max, rel=1e-12)
        assert sym.row in (0, ch.lattice.ny - 1)


@pytest.mark.parametrize("wall, op, kernel, h, dx_over_h", [
    ("takeda", "mcgvt", "wendland-c4", 0.05, 0.25), ("gp-asm", "mcgvt", "gaussian", 0.025, 0.5),
    ("gp-u0m", "mvt", "quintic-spline", 0.05, 0.5), ("takeda", "mvt", "cubic-spline", 0.05, 0.5),
])
def test_consistency_symbol_bound_other_kernels_and_spacings(wall, op, kernel, h, dx_over_h):
    _check_against_whole(wall, op, kernel, h, dx_over_h)


@pytest.mark.slow
@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "ffp", "takeda"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
@pytest.mark.parametrize("h", [0.025, 0.02, 0.01])
def test_consistency_symbol_bound_along_the_fine_ladder(wall, op, h):
    _check_against_whole(wall, op, "gaussian3", h, 0.5)


@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
def test_fine_mirror_wall_bound_is_the_infinite_lattices(op):
    # h = 0.005 (400 rows, 401 blocks): U0M/FFP/ASM blocks have no wall modes, so the bound
    # is the bulk symbol's (sampled from the kernel alone in _independent)
    bulk = bulk_symbol_bound(op, "gaussian3", 0.5, n_k=81)
    for wall in ("gp-asm", "gp-u0m", "ffp"):
        b = stability_bound(Channel(wall, op, "gaussian3", 0.005, 0.5))
        assert len(b.kx_all) == 401 and len(b.dt_factor_kx) == 401
        assert b.dt_factor_max == pytest.approx(bulk, rel=0.01)
        assert b.row == 200                                      # a bulk mode: the middle row


def test_fine_takeda_bound_is_the_wall_mode_of_a_coarse_whole_channel():
    # Takeda's critical mode is localised at a wall and does not depend on the row count: the
    # fine channel (h = 0.005) has every kx of the coarse one (h = 0.05) among its own
    coarse = stability_bound(Channel("takeda", "mvt", "gaussian3", 0.05, 0.5), method="table")
    fine = stability_bound(Channel("takeda", "mvt", "gaussian3", 0.005, 0.5))
    assert fine.dt_factor_max <= coarse.dt_factor_max * (1 + ROUNDING)
    assert fine.dt_factor_max == pytest.approx(coarse.dt_factor_max, rel=1e-9)
    assert fine.row in (0, 399)


def test_bounds_are_cached_by_what_they_depend_on():
    stability._BOUNDS.clear()
    ch = Channel("gp-u0m", "mcgvt", "gaussian3", 0.02, 0.5)
    first = stability_bound(ch)
    assert stability_bound(Channel("gp-u0m", "mcgvt", "gaussian3", 0.02, 0.5)) is first
    assert stability_bound(ch, method="table") is not first            # another method, another entry
    other = stability_bound(Channel("gp-u0m", "mcgvt", "gaussian3", 0.02, 0.5, eta2=0.01 * 0.02**2))
    assert other is not first and other.dt_factor_max > first.dt_factor_max   # eta2 softens the pairs
    assert stability_bound(Channel("takeda", "mcgvt", "gaussian3", 0.02, 0.5)).dt_factor_max \
        < first.dt_factor_max
    for h in (0.1, 0.05):
        for wall in ("gp-asm", "gp-u0m", "ffp", "takeda"):
            for op in ("mvt", "mcgvt"):
                for kernel in ("gaussian3", "wendland-c2", "wendland-c4", "quintic-spline"):
                    stability_bound(Channel(wall, op, kernel, h, 0.5))
    assert len(stability._BOUNDS) == stability.CACHE_SIZE


def test_symbol_and_table_refuse_shifts():
    ch = Channel("gp-asm", "mvt", "gaussian3", 0.1, 1.0)
    for method in ("symbol", "table"):
        with pytest.raises(InputError, match=f"`method` '{method}'"):
            stability_bound(ch, row_shift=np.zeros(10), method=method)
    with pytest.raises(InputError, match="`method`"):
        stability_bound(ch, method="dense")
