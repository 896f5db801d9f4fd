"""The discrete SPH Laplacian on the channel lattice: edge pairs, bulk bias, walls, discrete vs continuous."""
from fractions import Fraction

import numpy as np
import pytest
from scipy.special import exp1

from sphverify import laplacian
from sphverify.errors import InputError
from sphverify.fields import Linear, Quadratic
from sphverify.kernels import KERNELS
from sphverify.solver.discrete import Channel, discrete_laplacian
from sphverify.solver.lattice import UNBOUNDED_CUTOFF
from sphverify.solver.stability import bulk_laplacian_of_quadratic

from _solver_reference import reference_rows

WALL_IDS = ["gp-asm", "gp-u0m", "ffp", "takeda"]
H = 0.1


@pytest.mark.parametrize("wall", WALL_IDS)
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
def test_discrete_operator_matches_integer_offset_reference(wall, op):
    field = Quadratic() + Linear(0.3, 0.0)
    y, v = discrete_laplacian(field, wall, op, "gaussian3", H, 0.5, Uw=0.0, Uw_top=0.7)
    yr, ref = reference_rows(field, wall, op, KERNELS.resolve("gaussian3"), H, Fraction(1, 2), 1.0, 0.0, 0.7)
    np.testing.assert_allclose(y, yr, rtol=0, atol=1e-15)
    scale = np.abs(ref).max() + 2.0 / H
    np.testing.assert_allclose(v, np.broadcast_to(ref[:, None], v.shape), rtol=0, atol=1e-13 * scale)


@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
def test_support_edge_pairs_at_q3_do_not_count(op):
    # dx/h = 1/2: offsets with m^2 + n^2 = 36 sit exactly at q = 3; the solver leaves them out
    # (open support). Counting them with the inside limit of the truncated Gaussian would
    # change every MVT row by ~1e-4 relative, far above rounding. (The only such offsets are
    # (0, +-6) and (+-6, 0): for MCGVT the first have e_x = 0 and the second dy = 0, so on a
    # field f(y) MCGVT does not see the edge at all, and the two counts agree.)
    k = KERNELS.resolve("gaussian3")
    _, v = discrete_laplacian("quadratic", "gp-asm", op, k, H, 0.5)
    _, open_ = reference_rows(Quadratic(), "gp-asm", op, k, H, Fraction(1, 2), 1.0, 0.0, 0.5, edge="open")
    _, closed = reference_rows(Quadratic(), "gp-asm", op, k, H, Fraction(1, 2), 1.0, 0.0, 0.5, edge="closed")
    assert np.abs(v[:, 0] - open_).max() < 1e-12
    if op == "mvt":
        assert np.abs(v[:, 0] - closed).min() > 1e-6
    else:
        assert np.abs(open_ - closed).max() < 1e-12


@pytest.mark.parametrize("shift", [1e-3, 0.1, 0.3137, 1.0 / 3.0, 0.7])
def test_support_edge_decision_is_independent_of_coordinate_rounding(shift):
    # a rigid x-translation of the whole lattice changes the rounding of every coordinate
    # (pairs at q = 3 land at 3 +- 1 ulp) but no separation: the result may not change
    shifted = np.full(20, shift * H)
    _, v1 = discrete_laplacian("quadratic", "gp-asm", "mvt", "gaussian3", H, 0.5, row_shift=shifted)
    _, v2 = discrete_laplacian("quadratic", "gp-asm", "mvt", "gaussian3", H, 0.5)
    np.testing.assert_allclose(v1, v2, rtol=0, atol=1e-12)


# measured at dx/h = 0.5 (the issue: MCGVT ~1 %, MVT with eta2 = 0.01 h^2 ~1 %)
@pytest.mark.parametrize("op, kernel, eta2_h2, ratio, lo, hi", [
    pytest.param("mvt", "gaussian3", 0.0, 0.5, -5e-4, -3e-4, id="mvt-gaussian3"),          # -4.06e-4
    pytest.param("mcgvt", "gaussian3", 0.0, 0.5, -0.0125, -0.0115, id="mcgvt-gaussian3"),  # -1.188 %
    pytest.param("mvt", "gaussian3", 0.01, 0.5, -0.0100, -0.0090, id="mvt-eta-gaussian3"),  # -0.945 %
    pytest.param("mcgvt", "gaussian3", 0.0, 0.25, -0.0012, -0.0009, id="mcgvt-gaussian3-0.25"),  # -0.104 %
    pytest.param("mvt", "gaussian", 0.0, 0.5, -1e-12, 1e-12, id="mvt-gaussian"),   # Poisson: e^{-4 pi^2}
])
@pytest.mark.parametrize("h", [0.1, 0.05])
def test_bulk_bias_of_quadratic_within_measured_bounds(op, kernel, eta2_h2, ratio, lo, hi, h):
    ch = Channel("gp-asm", op, kernel, h, ratio, eta2=eta2_h2)
    bias = bulk_laplacian_of_quadratic(ch) - 1.0
    assert lo <= bias <= hi
    # the same number from the cell-list solver at mid-channel of a tall channel
    B = 2.0 if kernel == "gaussian3" else 3.0
    y, v = discrete_laplacian("quadratic", "gp-asm", op, kernel, h, ratio, B=B, L=2.0, eta2=eta2_h2)
    assert v[len(y) // 2].mean() - 1.0 == pytest.approx(bias, abs=1e-11)


def test_mvt_eta2_bias_tends_to_its_continuum_value_for_the_gaussian():
    # continuum: L(y^2/2) = int t^2/(t + eps) e^{-t} dt = 1 - eps + eps^2 e^eps E1(eps), eps = eta2/h^2
    eps = 0.01
    exact = -eps + eps**2 * np.exp(eps) * exp1(eps)           # -0.959 %
    errs = []
    for ratio in (0.5, 0.25, 0.125):
        # h = 0.5: eta2 is in units of h^2 (the pair factor r^2 / (r^2 + eta2 h^2)), so eps is the same at any h
        ch = Channel("gp-asm", "mvt", "gaussian", 0.5, ratio, L=6 * 2 * 1.5, B=1.0, eta2=eps)
        errs.append(abs(bulk_laplacian_of_quadratic(ch) - 1.0 - exact))
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 2e-5 and errs[0] < 1e-3


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
@pytest.mark.parametrize("kernel", ["gaussian3", "wendland-c2", "gaussian"])
def test_linear_field_is_exact_on_the_unsheared_lattice(wall, op, kernel):
    # GP-ASM and Takeda continue the linear field exactly: the lattice is symmetric, L f = 0
    _, v = discrete_laplacian(Linear(1.0, 0.0), wall, op, kernel, H, 0.5)
    assert np.abs(v).max() < 1e-12 / H**2


def test_ffp_equals_gp_u0m_on_the_unsheared_lattice_and_differs_when_sheared():
    _, u0m = discrete_laplacian("couette", "gp-u0m", "mvt", "gaussian3", H, 0.5)
    _, ffp = discrete_laplacian("couette", "ffp", "mvt", "gaussian3", H, 0.5)
    np.testing.assert_allclose(ffp, u0m, rtol=0, atol=1e-12)
    shear = (np.arange(20) + 0.5) * 0.05 * 0.4       # Couette rows after t = 0.4
    _, u0m_s = discrete_laplacian("couette", "gp-u0m", "mvt", "gaussian3", H, 0.5, row_shift=shear)
    _, ffp_s = discrete_laplacian("couette", "ffp", "mvt", "gaussian3", H, 0.5, row_shift=shear)
    diff = np.abs(ffp_s - u0m_s).max()
    assert 3e-5 < diff / np.abs(u0m).max() < 1e-2     # measured 1.25e-4: the ghosts move, FFP rows do not
    import _readme
    (printed,) = _readme.after("differs by ", _readme.sentence("FFP equals GP-U0M on the unsheared lattice"))
    _readme.assert_as_printed(diff / np.abs(u0m).max(), printed, "FFP - GP-U0M on the sheared lattice")


def test_gp_asm_couette_exactness_is_lost_on_a_sheared_lattice_with_gaussian3_only():
    shear = (np.arange(20) + 0.5) * 0.05 * 0.4
    _, g3 = discrete_laplacian("couette", "gp-asm", "mvt", "gaussian3", H, 0.5, row_shift=shear)
    _, g = discrete_laplacian("couette", "gp-asm", "mvt", "gaussian", H, 0.5, row_shift=shear)
    assert np.abs(g).max() < 1e-11           # untruncated Gaussian: still exact
    assert np.abs(g3).max() > 1e-4           # derivative jump at q = 3: pairs cross the edge


def _gaussian_errors(field, wall, ratios, h=0.05):
    """max over rows y <= 3h of |discrete - continuous| * h^2 (units of f'(0) h and f'' h^2)."""
    errs = []
    for ratio in ratios:
        # L = 3 interaction radii, B large enough that rows y <= 3h never see the top wall
        y, v = discrete_laplacian(field, wall, "mvt", "gaussian", h, ratio, B=0.5, L=1.0)
        near = y <= 3 * h
        cont = laplacian(field, wall, "mvt", "gaussian", h, y[near])
        errs.append(np.abs(v[near].mean(axis=1) - cont).max() * h * h)
    return errs


@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_discrete_equals_continuous_for_smooth_continuations_with_the_gaussian(wall):
    # linear field: GP-ASM and Takeda continue it linearly, the lattice sum of a Gaussian times a
    # polynomial is exact up to e^{-pi^2 (h/dx)^2} (Poisson summation): rounding only
    assert max(_gaussian_errors("linear", wall, (0.5, 0.25))) < 1e-12


@pytest.mark.parametrize("wall, field", [("gp-u0m", "linear"), ("ffp", "linear"), ("takeda", "quadratic"),
                                         ("gp-asm", "quadratic")])
def test_discrete_converges_to_continuous_for_untruncated_gaussian(wall, field):
    # a kink (U0M, FFP) or a curvature jump (ASM, Takeda on a quadratic) at the wall: algebraic
    e = _gaussian_errors(field, wall, (0.5, 0.25))
    assert e[1] < 0.3 * e[0] and e[1] < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("wall", WALL_IDS)
@pytest.mark.parametrize("field", ["linear", "quadratic"])
def test_discrete_converges_to_continuous_for_untruncated_gaussian_three_levels(wall, field):
    e = _gaussian_errors(field, wall, (0.5, 0.25, 0.125))
    print(wall, field, e)
    if field == "linear" and wall in ("gp-asm", "takeda"):
        assert max(e) < 1e-12
    else:
        assert e[0] > e[1] > e[2] and e[2] < 0.3 * e[1]


@pytest.mark.parametrize("wall", WALL_IDS)
def test_discrete_vs_continuous_error_bounds_for_gaussian3(wall):
    h, errs = 0.1, []
    for ratio in (0.5, 0.25):
        y, v = discrete_laplacian("quadratic", wall, "mvt", "gaussian3", h, ratio)
        near = y <= 3 * h
        errs.append(np.abs(v[near].mean(axis=1) - laplacian("quadratic", wall, "mvt", "gaussian3", h,
                                                             y[near])).max())
    # measured (units of f'' = 1): ASM 1.1e-3 -> 3.6e-4, U0M/FFP 7.6e-4 -> 3.6e-4, Takeda 5.7e-3 -> 1.5e-3;
    # 3.6e-4 is the bulk bias of MVT/gaussian3 at dx/h = 0.25: the edge jump keeps it from vanishing
    assert errs[0] < 0.01 and errs[1] < 0.003 and errs[1] < errs[0]


@pytest.mark.parametrize("kwargs, match", [
    pytest.param(dict(h=0.0), "`h`", id="h-zero"),
    pytest.param(dict(h=float("nan")), "`h`", id="h-nan"),
    pytest.param(dict(dx_over_h=1.5), "dx_over_h", id="ratio-above-1"),
    pytest.param(dict(dx_over_h=0.0), "dx_over_h", id="ratio-zero"),
    pytest.param(dict(dx_over_h=0.3), "B/dx", id="not-integer-rows"),
    pytest.param(dict(wall="none"), "none", id="wall-none"),
    pytest.param(dict(wall="gp-asn"), "unknown wall", id="unknown-wall"),
    pytest.param(dict(operator="sph"), "unknown operator", id="unknown-operator"),
    pytest.param(dict(kernel="gauss"), "unknown kernel", id="unknown-kernel"),
    pytest.param(dict(eta2=-1e-4), "eta2", id="negative-eta2"),
    pytest.param(dict(h=0.5), "periodic length", id="support-longer-than-L/3"),
])
def test_channel_bad_input_raises(kwargs, match):
    args = dict(wall="gp-asm", operator="mvt", kernel="gaussian3", h=0.1, dx_over_h=0.5)
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        Channel(args.pop("wall"), args.pop("operator"), args.pop("kernel"), args.pop("h"),
                args.pop("dx_over_h"), **args)


def test_unbounded_cutoff_is_negligible():
    assert np.exp(-UNBOUNDED_CUTOFF**2) < 1e-15
