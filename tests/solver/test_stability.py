"""Stability bound of the explicit step from the eigenvalues of the discrete operator."""

import numpy as np
import pytest

from _independent import bulk_symbol_bound

from sphverify.errors import DivergedError
from sphverify.solver.discrete import Channel
from sphverify import simulate
from sphverify.solver.stability import stability_bound

H = 0.1


@pytest.mark.parametrize("op, lo, hi", [("mvt", 0.49, 0.51), ("mcgvt", 0.19, 0.21)])
def test_bound_of_mirror_walls_is_the_bulk_symbol_bound(op, lo, hi):
    # the issue: about 0.5 for MVT with gaussian3 at dx/h = 0.5
    bulk = bulk_symbol_bound(op, "gaussian3", 0.5, n_k=81)
    assert lo < bulk < hi
    for wall in ("gp-asm", "gp-u0m", "ffp"):
        b = stability_bound(Channel(wall, op, "gaussian3", H, 0.5)).dt_factor_max
        assert b == pytest.approx(bulk, rel=0.01)


def test_takeda_bound_is_lower_because_images_weigh_one_plus_d_over_da():
    # Takeda's image at depth d carries -(d/d_a) u_a: the diagonal grows by (1 + d/d_a) w, up to
    # 1 + 2 reach/dx = 13 for the first row. Measured: 0.290 (MVT), 0.168 (MCGVT) at dx/h = 0.5.
    mvt = stability_bound(Channel("takeda", "mvt", "gaussian3", H, 0.5))
    assert 0.28 < mvt.dt_factor_max < 0.30
    assert mvt.row in (0, 19)                       # the critical mode sits at a wall
    assert 0.16 < stability_bound(Channel("takeda", "mcgvt", "gaussian3", H, 0.5)).dt_factor_max < 0.18


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_bound_is_sharp(wall):
    # 3 % below the bound rounding stays at rounding; 5 % above, the critical mode (seeded by
    # rounding, ~1e-16) grows by |1 - 2 * 1.05| = 1.1 per step: far above 1 within 800 steps
    # (or overflows: DivergedError)
    b = stability_bound(Channel(wall, "mvt", "gaussian3", H, 0.5)).dt_factor_max
    steps = 800
    r = simulate("couette", wall, "mvt", h=H, dt_factor=0.97 * b, allow_unstable=True,
                 t_end=steps * 0.97 * b * H * H * 32, solver="particles")
    assert np.abs(r.deviation).max() < 1e-4 and r.u_row_spread < 1e-12
    try:
        r = simulate("couette", wall, "mvt", h=H, dt_factor=1.05 * b, allow_unstable=True,
                     t_end=steps * 1.05 * b * H * H * 32, solver="particles")
    except DivergedError as err:
        assert "step" in str(err) and "particle" in str(err)
    else:
        assert np.abs(r.deviation).max() > 1.0


def test_readme_stability_bounds():
    """The bounds the README prints (gaussian3, dx/h = 0.5, h = 0.1), at its digits."""
    import _readme
    text = _readme.sentence("is refused.", "README.md")
    figures = {("gp-asm", "mvt"): _readme.after("x-modes included: ", text)[0],
               ("gp-asm", "mcgvt"): _readme.after("dx/h = 0.5, ", text)[0],
               ("takeda", "mvt"): _readme.after("lower for Takeda: ", text, 2)[0],
               ("takeda", "mcgvt"): _readme.after("lower for Takeda: ", text, 2)[1]}
    for (wall, op), figure in figures.items():
        got = stability_bound(Channel(wall, op, "gaussian3", H, 0.5)).dt_factor_max
        _readme.assert_as_printed(got, figure, f"stability bound {wall}/{op}")
