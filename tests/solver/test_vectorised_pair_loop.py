"""The vectorised pieces of the halved pair loop: fast_exp, the Gaussian pair weight, the strip sort.

Independent values: ``math.exp`` (the C library's exp) for ``fast_exp``; the kernel's own
``shape_derivative_over_q`` for the specialised Gaussian weight; the one-sided reference loop
(``evaluate_reference``, a different traversal of a different cell grid) for the whole loop.
"""
import math

import numpy as np
import pytest
from numba import njit

from sphverify.fields import Quadratic
from sphverify.kernels import KERNELS
from sphverify.kernels._fastexp import FAST_EXP_MIN, fast_exp
from sphverify.kernels._jit import shape_derivative_over_q
from sphverify.kernels.gaussian import gaussian_dw_over_q_sq
from sphverify.solver._neighbours_jit import sort_into_strips
from sphverify.solver._step_jit import evaluate, evaluate_reference
from sphverify.solver._viscous_jit import gaussian_pair_weight, pair_weight
from sphverify.solver.discrete import Channel


@njit(error_model="numpy")
def _fast_exp_all(x, out):
    for i in range(x.size):
        out[i] = fast_exp(x[i])


@njit(error_model="numpy")
def _math_exp_all(x, out):
    for i in range(x.size):
        out[i] = math.exp(x[i])


def _ulps(x):
    a, b = np.empty_like(x), np.empty_like(x)
    _fast_exp_all(x, a)
    _math_exp_all(x, b)
    return np.abs(a - b) / np.spacing(b)


def test_fast_exp_is_within_one_ulp_of_exp_on_a_dense_grid_of_the_gaussian_range():
    assert _ulps(np.linspace(-9.0, 0.0, 2_000_001)).max() <= 1.0      # gaussian3: q^2 < 9
    assert _ulps(np.linspace(-40.0, 0.0, 2_000_001)).max() <= 1.0     # gaussian: q^2 < 36 (cut-off 6)


def test_fast_exp_is_within_one_ulp_of_exp_down_to_its_domain_limit():
    x = -np.random.default_rng(7).uniform(0.0, -FAST_EXP_MIN, 200_000)
    assert _ulps(np.concatenate([x, [0.0, -1e-300, FAST_EXP_MIN]])).max() <= 1.0


def test_fast_exp_edges():
    assert fast_exp(0.0) == 1.0
    assert fast_exp(-800.0) == 0.0 and fast_exp(-math.inf) == 0.0       # exp's subnormals: < 3e-308
    assert math.isnan(fast_exp(math.nan))                                # NaN reaches the finiteness check


def test_fast_exp_loop_compiles_to_vector_code():
    x = np.linspace(-9.0, 0.0, 64)
    _fast_exp_all(x, np.empty_like(x))
    ir = next(iter(_fast_exp_all.inspect_llvm().values()))
    assert " x double>" in ir


@pytest.mark.parametrize("kernel", ["gaussian", "gaussian3"])
def test_gaussian_block_weight_is_the_kernels_shape_derivative_over_q(kernel):
    """The q^2 form the loop calls is shape_derivative_over_q itself (to 1e-15 relative) at the same q^2 = q * q."""
    k = KERNELS.resolve(kernel)
    q = np.linspace(1e-3, 2.999, 20_001)
    sq = np.array([gaussian_dw_over_q_sq(v * v) for v in q])
    ref = np.array([shape_derivative_over_q(k.record, v) for v in q])
    np.testing.assert_allclose(sq, ref, rtol=1e-15, atol=0)


@pytest.mark.parametrize("operator_code,eta2,plain", [(0, 0.0, True), (0, 1e-4, False), (1, 0.0, False), (1, 1e-4, False)])
def test_gaussian_pair_weight_matches_pair_weight(operator_code, eta2, plain):
    """From r^2 (no square root) it differs from shape_derivative_over_q(sqrt(r^2) / h) only by the rounding of q^2.

    q^2 = r^2 / h^2 and (sqrt(r^2) / h)^2 differ by a few ulp, which exp turns into a relative
    difference of a few ulp times q^2 <= 9: 1e-14 bounds it.
    """
    h, fscale = 0.1, 3.7
    rng = np.random.default_rng(11)
    dxp = rng.uniform(-0.3, 0.3, 5000)
    dyp = rng.uniform(-0.3, 0.3, 5000)
    r2 = dxp * dxp + dyp * dyp
    keep = (r2 < 0.09 * (1 - 1e-10)) & (r2 > 0)
    for a, b in zip(dxp[keep], r2[keep]):
        fast = gaussian_pair_weight(operator_code, a, b, 1.0 / (h * h), fscale, eta2, plain)
        ref = pair_weight(KERNELS.resolve("gaussian3").record, operator_code, a, b, h, fscale, eta2)
        assert fast == pytest.approx(ref, rel=1e-14, abs=0)


def test_strip_sort_halo_columns_copy_the_wrapped_columns():
    rng = np.random.default_rng(5)
    L, ncx, ncy, m = 2.0, 7, 4, 2
    x = rng.uniform(-1.0, 1.0, 300)
    y = rng.uniform(0.0, 1.0, 300)
    src, shift, start = sort_into_strips(x, y, -1.0, 0.0, L / ncx, 0.25, ncx, ncy, m, L)
    ne = ncx + 2 * m
    cx = np.floor((x + 1.0) / (L / ncx)).astype(int)
    assert start[-1] == 300 + np.count_nonzero(cx < m) + np.count_nonzero(cx >= ncx - m)   # + halo copies
    real = np.concatenate([np.arange(start[cy * ne + m], start[cy * ne + m + ncx]) for cy in range(ncy)])
    assert np.array_equal(np.sort(src[real]), np.arange(300)) and np.all(shift[real] == 0.0)
    for cy in range(ncy):
        for e in range(ne):
            cx = (e - m) % ncx
            ks = np.arange(start[cy * ne + e], start[cy * ne + e + 1])
            xs = x[src[ks]] + shift[ks]
            assert np.all(xs >= -1.0 + (e - m) * L / ncx - 1e-12) and np.all(xs < -1.0 + (e - m + 1) * L / ncx + 1e-12)
            assert np.all((y[src[ks]] >= cy * 0.25) & (y[src[ks]] < (cy + 1) * 0.25))
            np.testing.assert_array_equal(
                np.sort(src[ks]), np.sort(src[np.arange(start[cy * ne + m + cx], start[cy * ne + m + cx + 1])]))


@pytest.mark.parametrize("kernel", ["gaussian3", "gaussian", "wendland-c2"])
@pytest.mark.parametrize("wall", ["gp-asm", "gp-u0m", "ffp", "takeda"])
@pytest.mark.parametrize("op,eta2", [("mvt", 0.0), ("mvt", 1e-4), ("mcgvt", 0.0)])     # absolute eta^2
def test_vectorised_halved_loop_matches_the_one_sided_reference(kernel, wall, op, eta2):
    """Sheared, row-shifted lattice; L = 3 interaction radii for the Gaussian (the fewest columns)."""
    k = KERNELS.resolve(kernel)
    h = 0.1 if k.code != 0 else 0.05
    L = 2.0 if k.code != 0 else 0.925          # 3 cells of >= 6h: ncx = 3
    ch = Channel(wall, op, kernel, h, 0.5, L=L, eta2=eta2 / (h * h))
    lat = ch.lattice
    rng = np.random.default_rng(3)
    x, y, row = lat.fluid()
    x = x + rng.uniform(-1, 1, lat.ny)[row] + 0.21 * y
    x = x - lat.L * np.floor((x + 0.5 * lat.L) / lat.L)
    u = Quadratic().value(y) + rng.normal(0, 1e-3, y.size)
    ffp_x = ch.ffp[0] + np.where(ch.ffp[2] == 2, 0.37, 0.0)
    ffp_x = ffp_x - lat.L * np.floor((ffp_x + 0.5 * lat.L) / lat.L)
    outs = []
    for fn in (evaluate, evaluate_reference):
        out, flux = np.empty(y.size), np.zeros(2)
        fn(x, y, u, ch.ffp._replace(x=ffp_x), ch.geometry, ch.pair, ch.walls(0.0, 0.5), out, flux)
        outs.append((out, flux))
    scale = np.abs(outs[1][0]).max()
    np.testing.assert_allclose(outs[0][0], outs[1][0], rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(outs[0][1], outs[1][1], rtol=1e-12, atol=1e-13 * scale)


@pytest.mark.parametrize("kernel", ["gaussian3", "wendland-c2"])
@pytest.mark.parametrize("bad", ["x", "u"])
def test_a_nan_position_or_velocity_reaches_the_result(kernel, bad):
    """No mask may swallow a NaN: the façade's finiteness check must see it (no fastmath, no clipping)."""
    ch = Channel("gp-asm", "mvt", kernel, 0.1, 0.5)
    x, y, _ = ch.lattice.fluid()
    u = y.copy()
    (x if bad == "x" else u)[37] = math.nan
    out, flux = np.empty(y.size), np.zeros(2)
    evaluate(x, y, u, ch.ffp, ch.geometry, ch.pair, ch.walls(0.0, 1.0), out, flux)
    assert np.isnan(out).any()
