"""Kernels: normalisation in 1-3 D, derivative, moments, against scipy/mpmath quadrature."""
import math

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad

import _readme

from sphverify import KERNELS
from sphverify.errors import InputError

IDS = KERNELS.ids()
SPHERE = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}


def _radial_integral(kernel, fn, power):
    """Integral over q of fn(q) q^power, split at breakpoints (scipy quad)."""
    edges = [0.0, *kernel.breakpoints, min(kernel.support, 12.0)]
    return sum(quad(lambda q: fn(q) * q**power, a, b, epsabs=1e-15, epsrel=1e-13, limit=200)[0]
               for a, b in zip(edges[:-1], edges[1:]))


def test_kernel_ids_are_the_six_of_the_issue():
    assert IDS == sorted(["gaussian", "gaussian3", "wendland-c2", "wendland-c4",
                          "cubic-spline", "quintic-spline"])


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("kid", IDS)
def test_kernel_integrates_to_one_in_every_dimension(kid, dim):
    k = KERNELS.resolve(kid)
    h = 0.37
    total = SPHERE[dim] * _radial_integral(k, lambda q: float(k.w(q * h, h, dim)) * h**dim, dim - 1)
    assert abs(total - 1.0) < 1e-12


@pytest.mark.parametrize("dim", [1, 3])
def test_gaussian3_normalisation_uses_erf3_not_one(dim):
    # with erf(3) replaced by 1 the constant is off by ~2e-5: the test would see it
    k = KERNELS.resolve("gaussian3")
    mp.mp.dps = 30
    w = lambda q: (mp.exp(-q * q) - mp.exp(-9)) * q ** (dim - 1)
    ref = 1 / (SPHERE[dim] * mp.quad(w, [0, 3]))
    assert abs(k.norm(dim) - float(ref)) < 1e-15 * float(ref)


@pytest.mark.parametrize("kid", IDS)
def test_kernel_derivative_matches_central_difference(kid):
    k = KERNELS.resolve(kid)
    h, d = 0.8, 1e-6
    s = np.array([0.013, 0.3, 0.77, 1.21, 1.6, 2.05, 2.9]) * h
    s = s[s / h < min(k.support, 20) - 2 * d]
    s = s[np.all(np.abs(s[:, None] / h - np.array(k.breakpoints or [99.0])) > 1e-3, axis=1)]
    fd = (k.w(s + d, h) - k.w(s - d, h)) / (2 * d)
    assert np.allclose(k.dwds(s, h), fd, rtol=1e-7, atol=1e-9 * np.abs(fd).max())


@pytest.mark.parametrize("kid", IDS)
def test_radial_factor_is_derivative_over_distance_and_finite_at_zero(kid):
    k = KERNELS.resolve(kid)
    s = np.array([0.0, 1e-9, 0.4, 1.3])
    f = k.dwds_over_s(s, 1.0)
    assert np.all(np.isfinite(f)) and np.all(f < 0)
    assert np.allclose(f[1:], k.dwds(s[1:], 1.0) / s[1:], rtol=1e-12)
    assert abs(f[0] - f[1]) < 1e-7 * abs(f[0])


@pytest.mark.parametrize("kid", IDS)
def test_laplacian_consistency_moment_is_minus_one(kid):
    # int eta^2 (1/s) dW/ds dA = pi int s^2 W'(s) ds = -1 is what makes L f = f'' in the bulk
    k = KERNELS.resolve(kid)
    val = math.pi * _radial_integral(k, lambda q: float(k.shape_derivative(q)), 2) * k.norm(2)
    assert abs(val + 1.0) < 1e-12


@pytest.mark.parametrize("kid", IDS)
def test_second_moment_against_mpmath(kid):
    # M2 = int s^2 W dA in 2D (h = 1); the reference integrates the shape in mpmath
    k = KERNELS.resolve(kid)
    mp.mp.dps = 25
    shape = {
        "gaussian": lambda q: mp.exp(-q * q),
        "gaussian3": lambda q: mp.exp(-q * q) - mp.exp(-9),
        "wendland-c2": lambda q: (1 - q / 2) ** 4 * (2 * q + 1),
        "wendland-c4": lambda q: (1 - q / 2) ** 6 * (mp.mpf(35) / 4 * q * q + 9 * q + 3),
        "cubic-spline": lambda q: 1 - 1.5 * q**2 + 0.75 * q**3 if q < 1 else 0.25 * (2 - q) ** 3,
        "quintic-spline": lambda q: (3 - q) ** 5 - 6 * max(2 - q, 0) ** 5 + 15 * max(1 - q, 0) ** 5,
    }[kid]
    edges = [0, *k.breakpoints, k.support if math.isfinite(k.support) else mp.inf]
    norm = 2 * mp.pi * mp.quad(lambda q: shape(q) * q, edges)
    m2 = 2 * mp.pi * mp.quad(lambda q: shape(q) * q**3, edges) / norm
    got = SPHERE[2] * _radial_integral(k, lambda q: float(k.w(q, 1.0)), 3)
    assert abs(got - float(m2)) < 1e-12 * float(m2)
    if kid == "gaussian":
        assert abs(got - 1.0) < 1e-13        # int s^2 e^{-s^2}/pi dA = 1


@pytest.mark.parametrize("kid", IDS)
def test_support_is_open_at_the_edge(kid):
    k = KERNELS.resolve(kid)
    if not math.isfinite(k.support):
        pytest.skip("unbounded support")
    q = np.array([k.support, k.support + 1e-12, k.support * (1 - 1e-12)])
    assert k.shape(q)[0] == 0.0 and k.shape_derivative(q)[0] == 0.0 and k.shape(q)[1] == 0.0
    assert k.shape_derivative(q)[2] != 0.0 or kid != "gaussian3"


def test_compiled_shapes_match_python_versions():
    for k in KERNELS:
        for q in (0.0, 0.5, 1.0, 1.5, 2.5):
            assert k._dw_over_q(q) == k._dw_over_q.py_func(q)


@pytest.mark.parametrize("args, match", [
    pytest.param(dict(s=1.0, h=0.0), "`h`", id="h-zero"),
    pytest.param(dict(s=1.0, h=-1.0), "`h`", id="h-negative"),
    pytest.param(dict(s=1.0, h=float("nan")), "`h`", id="h-nan"),
])
def test_kernel_rejects_bad_h(args, match):
    with pytest.raises(InputError, match=match):
        KERNELS.resolve("gaussian").w(**args)


def test_kernel_rejects_bad_dimension_and_id():
    with pytest.raises(ValueError, match="`dim`"):
        KERNELS.resolve("gaussian").norm(4)
    with pytest.raises(InputError, match="valid: cubic-spline, gaussian"):
        KERNELS.resolve("gauss")


def test_code_dispatch_reaches_each_kernels_own_shape_functions():
    from sphverify.kernels._jit import shape, shape_derivative, shape_derivative_over_q

    for k in KERNELS:
        for q in (0.0, 0.3, 1.0, 1.7, 2.5, 2.99, 3.5):
            assert (shape(k.record, q) == k._w(q) and shape_derivative(k.record, q) == k._dw(q)
                    and shape_derivative_over_q(k.record, q) == k._dw_over_q(q)), (k.id, q)


def test_pysph_comparison_figures_of_the_cut_gaussian_and_eta():
    """docs/pysph_comparison.md, "Caveats": gaussian3's 2-D normalisation against PySPH's uncut
    e^{-q^2}/(pi h^2) (0.12 %), and eta h^2 = 0.01 h^2 on the nearest pair at dx/h = 0.5 (4 %)."""
    doc = "docs/pysph_comparison.md"
    k = KERNELS.resolve("gaussian3")
    h = 0.37
    sigma = float(k.w(np.array([0.0]), h)[0]) * math.pi * h * h / (1.0 - math.exp(-9.0))
    assert sigma == pytest.approx(1.0 / (1.0 - 10.0 * math.exp(-9.0)), rel=1e-13)   # the page's formula
    (norm,) = _readme.after("the normalisations differ by ", _readme.sentence("normalisations differ by", doc))
    _readme.assert_as_printed(100.0 * (sigma - 1.0), norm, "normalisation difference, %")
    (weight,) = _readme.after("nearest-pair weight by ", _readme.sentence("nearest-pair weight by", doc))
    r2 = 0.5 ** 2                                      # nearest pair at r = dx = h/2, in units of h^2
    _readme.assert_as_printed(100.0 * (1.0 - r2 / (r2 + 0.01)), weight, "eta's change of the weight, %")
