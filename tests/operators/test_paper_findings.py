"""The seed paper's continuous-level findings (sections V.B-V.C, Figures 4-7), as tests."""
import math

import mpmath as mp
import numpy as np
import pytest

from _independent import U0M_LINEAR_WALL_VALUE

import sphverify
from sphverify import KERNELS

KERNEL_IDS = KERNELS.ids()
OPS = ["mvt", "mcgvt"]


def _line_moment(kid):
    """sigma_2 * int_0^R w(q) dq by mpmath from the kernel's defining formula."""
    mp.mp.dps = 25
    shape = {
        "gaussian": (lambda q: mp.exp(-q * q), [0, mp.inf], 1 / mp.pi),
        "gaussian3": (lambda q: mp.exp(-q * q) - mp.exp(-9), [0, 3], 1 / (mp.pi * (1 - 10 * mp.exp(-9)))),
        "wendland-c2": (lambda q: (1 - q / 2) ** 4 * (2 * q + 1), [0, 2], 7 / (4 * mp.pi)),
        "wendland-c4": (lambda q: (1 - q / 2) ** 6 * (mp.mpf(35) / 4 * q * q + 9 * q + 3), [0, 2], 3 / (4 * mp.pi)),
        "cubic-spline": (lambda q: 1 - 1.5 * q**2 + 0.75 * q**3 if q < 1 else 0.25 * (2 - q) ** 3,
                         [0, 1, 2], 10 / (7 * mp.pi)),
        "quintic-spline": (lambda q: (3 - q) ** 5 - 6 * max(2 - q, 0) ** 5 + 15 * max(1 - q, 0) ** 5,
                           [0, 1, 2, 3], 7 / (478 * mp.pi)),
    }[kid]
    w, edges, sigma = shape
    return float(sigma * mp.quad(w, edges))


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_asm_and_takeda_laplacian_of_linear_field_vanishes_everywhere(kid, wall, op):
    h = 0.05
    y = np.linspace(0.0, 3.5 * h, 36)
    got = sphverify.laplacian("linear", wall, op, kid, h, y)
    assert np.max(np.abs(got)) < 1e-11 / h


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_u0m_linear_wall_value_is_a_kernel_moment_and_doubles_when_h_halves(kid, op):
    # L(0) = -c int_{y'>0} y' g (1/s) W' dA = (4 sigma_2 / h) int_0^R w dq for MVT; MCGVT: x 4/3
    ratio = 1.0 if op == "mvt" else 4.0 / 3.0
    want = 4.0 * _line_moment(kid) * ratio
    for h in (0.1, 0.05, 0.025):
        got = sphverify.laplacian("linear", "gp-u0m", op, kid, h, [0.0])[0]
        assert abs(got * h - want) < 1e-12 * want
    if kid == "gaussian" and op == "mvt":
        assert abs(want - 2.0 / math.sqrt(math.pi)) < 1e-14


@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_mcgvt_u0m_linear_wall_value_is_four_thirds_of_mvt(kid):
    h = 0.04
    mvt = sphverify.laplacian("linear", "gp-u0m", "mvt", kid, h, [0.0])[0]
    mcg = sphverify.laplacian("linear", "gp-u0m", "mcgvt", kid, h, [0.0])[0]
    assert abs(mcg / mvt - 4.0 / 3.0) < 1e-12


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kid", KERNEL_IDS)
@pytest.mark.parametrize("wall, want", [("gp-asm", 0.0), ("gp-u0m", 0.5), ("ffp", 0.5), ("takeda", 0.5)])
def test_quadratic_wall_values_are_0_half_half_for_every_kernel(wall, want, kid, op):
    for h in (0.1, 0.02):
        got = sphverify.laplacian("quadratic", wall, op, kid, h, [0.0])[0]
        assert abs(got - want) < 1e-12


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kid", ["gaussian", "gaussian3", "wendland-c2", "quintic-spline"])
@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "takeda"])
def test_quadratic_converges_to_one_away_from_the_wall(wall, kid, op):
    h = 0.05
    k = KERNELS.resolve(kid)
    q = np.linspace(0.0, 6.0, 61)
    err = np.abs(sphverify.laplacian("quadratic", wall, op, kid, h, q * h) - 1.0)
    assert err[0] >= 0.5 - 1e-12                       # wrong at the wall ...
    far = q >= min(k.support, 6.0)
    assert np.all(err[far] < (1e-12 if math.isfinite(k.support) else 1e-15 + 1e-13))
    # ... and the error decays monotonically once the support leaves the wall region
    mid = (q > 1.0) & ~far
    assert np.all(np.diff(err[mid]) <= 1e-12)


@pytest.mark.parametrize("kid", KERNEL_IDS)
def test_ffp_equals_gp_u0m_at_the_continuous_level_consistency(kid):
    # a consistency check: both fill the wall side with Uw by construction. Where they differ (the
    # sheared lattice) they are compared in tests/solver/test_discrete.py
    h = 0.05
    y = np.linspace(0, 3 * h, 13)
    for field in ("linear", "quadratic", "sine"):
        a = sphverify.laplacian(field, "ffp", "mvt", kid, h, y, Uw=0.0)
        b = sphverify.laplacian(field, "gp-u0m", "mvt", kid, h, y, Uw=0.0)
        assert np.array_equal(a, b)


@pytest.mark.parametrize("kid", ["gaussian", "gaussian3"])
@pytest.mark.parametrize("field", ["linear", "quadratic"])
@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "takeda"])
def test_mvt_and_mcgvt_are_alike_but_not_identical(wall, field, kid):
    # the paper: "MVT and MCGVT perform similarly"; they agree at the wall (quadratic) and in
    # the bulk, and differ near the wall by less than the wall error itself
    h = 0.05
    y = np.linspace(0, 3 * h, 31)
    a = sphverify.laplacian(field, wall, "mvt", kid, h, y)
    b = sphverify.laplacian(field, wall, "mcgvt", kid, h, y)
    exact = 0.0 if field == "linear" else 1.0
    wall_err = np.max(np.abs(a - exact))
    assert np.max(np.abs(a - b)) <= 0.5 * wall_err + 1e-12 / h


@pytest.mark.parametrize("kid, closed", sorted(U0M_LINEAR_WALL_VALUE.items()))
def test_u0m_linear_wall_value_closed_forms_of_the_readme_table(kid, closed):
    got = sphverify.laplacian("linear", "gp-u0m", "mvt", kid, 1.0, [0.0])[0]
    assert abs(got - closed) < 1e-13


@pytest.mark.parametrize("kid, closed", sorted(U0M_LINEAR_WALL_VALUE.items()))
def test_readme_kernel_table_prints_the_u0m_wall_values(kid, closed):
    """The README's kernel table (10 decimals) against the closed forms worked out by hand,
    MCGVT = 4/3 of MVT, and against the computed wall values."""
    import _readme
    cells = _readme.row((f"`{kid}`",))
    mvt, mcgvt = cells[1], cells[2]
    _readme.assert_as_printed(closed, mvt, f"{kid}: closed form, MVT")
    _readme.assert_as_printed(4 / 3 * closed, mcgvt, f"{kid}: 4/3 closed form, MCGVT")
    for op, figure in (("mvt", mvt), ("mcgvt", mcgvt)):
        got = sphverify.laplacian("linear", "gp-u0m", op, kid, 1.0, [0.0])[0]
        _readme.assert_as_printed(got, figure, f"{kid}: computed, {op}")
