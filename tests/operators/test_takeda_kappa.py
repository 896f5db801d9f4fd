"""Takeda's imaginary particles as a continuous boundary integral: kappa(d).

Independent values: an mpmath 2D integral in Cartesian coordinates, closed
forms (untruncated Gaussian, gaussian3 with MVT, the d -> 0 limit), the
continuous Takeda Laplacian of ``sphverify.laplacian`` (2D polar quadrature or
closed form) and the discrete image sum of the particle solver on refined lattices.
"""
import math

import mpmath as mp
import numpy as np
import pytest
from numba import njit

from _independent import U0M_LINEAR_WALL_VALUE

import sphverify
from sphverify.errors import InputError
from sphverify.fields import Polynomial, Sine
from sphverify.operators._gaussian_line_jit import line_weight
from sphverify.solver._viscous_jit import EDGE_RTOL, pair_weight
from sphverify.solver.discrete import Channel
from sphverify.solver.lattice import UNBOUNDED_CUTOFF
from sphverify.operators.takeda_kappa import takeda_coefficient
from sphverify.solver.takeda_rows import takeda_row_coefficients

KERNEL_IDS = ["gaussian", "gaussian3", "wendland-c2", "wendland-c4", "cubic-spline", "quintic-spline"]
OPS = ["mvt", "mcgvt"]


def _scale(op, kern, h=1.0):
    """c sigma_2 / h^2: kappa = scale * K(d/h)."""
    return sphverify.OPERATORS.resolve(op).prefactor(2) * sphverify.KERNELS.resolve(kern).norm(2) / h**2


# --------------------------------------------------------------------------- mpmath, 2D Cartesian
# The kernels' own formulas, written here (not sphverify's functions): shape w(q), its w'(q)/q
# derived by hand, support R and the points where a piece changes. sigma_2 = 1/(2 pi int w q dq).
def _cubic(q):
    return 1 - 1.5 * q**2 + 0.75 * q**3 if q < 1 else 0.25 * (2 - q)**3 if q < 2 else 0


def _cubic_d(q):
    return -3 + 2.25 * q if q < 1 else -0.75 * (2 - q)**2 / q if q < 2 else 0


def _quintic(q):
    return sum(c * (b - q)**5 for c, b in ((1, 3), (-6, 2), (15, 1)) if q < b)


def _quintic_d(q):
    return sum(-5 * c * (b - q)**4 for c, b in ((1, 3), (-6, 2), (15, 1)) if q < b) / q


_OWN_KERNELS = {   # id: (w, w'/q, R, breakpoints)
    "gaussian": (lambda q: mp.exp(-q * q), lambda q: -2 * mp.exp(-q * q), math.inf, ()),
    "gaussian3": (lambda q: mp.exp(-q * q) - mp.exp(-9), lambda q: -2 * mp.exp(-q * q), 3.0, ()),  # shifted
    "wendland-c2": (lambda q: (1 - q / 2)**4 * (2 * q + 1), lambda q: -5 * (1 - q / 2)**3, 2.0, ()),
    "wendland-c4": (lambda q: (1 - q / 2)**6 * (8.75 * q * q + 9 * q + 3),
                    lambda q: -7 * (1 - q / 2)**5 * (5 * q + 2), 2.0, ()),
    "cubic-spline": (_cubic, _cubic_d, 2.0, (1.0,)),
    "quintic-spline": (_quintic, _quintic_d, 3.0, (1.0, 2.0)),
}
_OWN_PREFACTOR = {"mvt": 2, "mcgvt": 8}      # c = 2 (MVT), 2(d + 2) in 2D (MCGVT)


def test_own_kernel_table_is_every_kernel():
    assert set(_OWN_KERNELS) == set(KERNEL_IDS)


def _mp_reference(op, kern, a, dps=15):
    r"""kappa(a) at h = 1 as the iterated Cartesian integral over the half-plane beyond the wall.

    eta = d + |y'| is the depth of the source below the particle, 1 + |y'|/d = eta/a;
    the x'-integral is split where the kernel changes piece, both are tanh-sinh. Kernel, norm
    and prefactor from the formulas above, not from sphverify.
    """
    w, dwq, R, breakpoints = _OWN_KERNELS[kern]
    mcgvt = op == "mcgvt"
    with mp.workdps(dps):
        edges = [0, *breakpoints, mp.inf if math.isinf(R) else R]
        sigma = 1 / (2 * mp.pi * mp.quad(lambda q: w(q) * q, edges))

        def inner(eta):
            def f(x):
                g = x * x / (x * x + eta * eta) if mcgvt else 1
                return g * dwq(mp.sqrt(x * x + eta * eta))
            if math.isinf(R):
                xs = [0, mp.inf]
            else:
                xs = sorted([mp.mpf(0), mp.sqrt(R * R - eta * eta)]
                            + [mp.sqrt(b * b - eta * eta) for b in breakpoints if b > eta])
            return 2 * (eta / a) * mp.quad(f, xs)
        etas = ([mp.mpf(a)] + [mp.mpf(b) for b in breakpoints if b > a]
                + [mp.inf if math.isinf(R) else mp.mpf(R)])
        return float(_OWN_PREFACTOR[op] * sigma * mp.quad(inner, etas))


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kern", [k if k != "gaussian" else pytest.param(k, marks=pytest.mark.slow)
                                  for k in KERNEL_IDS])   # the Gaussian: closed form below
def test_against_mpmath_2d_integral(kern, op):
    a = 1.3
    ref = _mp_reference(op, kern, a)
    assert ref < 0
    got = float(takeda_coefficient(op, kern, 1.0, a))
    assert abs(got / ref - 1) < 1e-10


@pytest.mark.slow
@pytest.mark.parametrize("kern, op, a", [
    (k, o, a) for k in KERNEL_IDS for o in OPS for a in (0.03, 0.3, 1.9, 2.6)
    if a < sphverify.KERNELS.resolve(k).support])
def test_against_mpmath_2d_integral_more_points(kern, op, a):
    ref = _mp_reference(op, kern, a)
    got = float(takeda_coefficient(op, kern, 1.0, a))
    assert abs(got / ref - 1) < 1e-10


# --------------------------------------------------------------------------- closed forms
def _gaussian_closed(op, a):
    r"""K(a) of the untruncated Gaussian, in 30 digits.

    MVT: K = -sqrt(pi) e^{-a^2} / a. MCGVT: K = -(4/(3a)) e^{-a^2} I with
    I = int_0^inf t^4/(t^2+a^2) e^{-t^2} dt = sqrt(pi)/4 - a^2 sqrt(pi)/2 + (pi a^3/2) erfcx(a)
    (t^4/(t^2+a^2) = t^2 - a^2 + a^4/(t^2+a^2)); the cancellation is harmless in 30 digits.
    """
    with mp.workdps(30):
        a = mp.mpf(a)
        if op == "mvt":
            return float(-mp.sqrt(mp.pi) * mp.exp(-a * a) / a)
        erfcx = mp.exp(a * a) * mp.erfc(a)
        i = mp.sqrt(mp.pi) / 4 - a * a * mp.sqrt(mp.pi) / 2 + mp.pi * a**3 / 2 * erfcx
        return float(-4 / (3 * a) * mp.exp(-a * a) * i)


@pytest.mark.parametrize("op", OPS)
def test_gaussian_closed_form(op):
    a = np.array([1e-6, 0.01, 0.2, 0.5, 1.0, 2.0, 3.5, 5.0])
    h = 0.07
    got = takeda_coefficient(op, "gaussian", h, a * h)
    want = np.array([_gaussian_closed(op, x) for x in a]) * _scale(op, "gaussian", h)
    assert np.all(np.abs(got / want - 1) < 1e-12)


def test_gaussian3_mvt_closed_form():
    # K = -(4/a) e^{-a^2} int_0^T t^2 e^{-t^2} dt, T = sqrt(9 - a^2)
    a = np.array([1e-5, 0.1, 0.7, 1.5, 2.5, 2.99])
    with mp.workdps(30):
        want = []
        for x in a:
            x = mp.mpf(x)
            T = mp.sqrt(9 - x * x)
            want.append(float(-4 / x * mp.exp(-x * x) * (mp.sqrt(mp.pi) / 4 * mp.erf(T) - T / 2 * mp.exp(-T * T))))
    got = takeda_coefficient("mvt", "gaussian3", 1.0, a)
    assert np.all(np.abs(got / (np.array(want) * _scale("mvt", "gaussian3")) - 1) < 1e-12)


@pytest.mark.parametrize("kern, closed", sorted(U0M_LINEAR_WALL_VALUE.items()))
def test_limit_at_the_wall_is_minus_the_u0m_wall_value(kern, closed):
    # d -> 0: h d kappa -> c sigma_2 Theta(1) int_0^R w'(q) q dq = -4 sigma_2 int_0^R w dq (MVT),
    # the U0M linear wall value of the README (4/3 of it for MCGVT); the error is O((d/h)^2)
    h, d = 0.3, 3e-8
    assert abs(h * d * float(takeda_coefficient("mvt", kern, h, d)) + closed) < 1e-11
    assert abs(h * d * float(takeda_coefficient("mcgvt", kern, h, d)) + 4 / 3 * closed) < 1e-11


# --------------------------------------------------------------------------- the continuous Laplacian
@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kern", KERNEL_IDS)
def test_constant_field_with_slip_is_kappa(kern, op):
    # f = 1, Uw = 0: the fluid part vanishes and the imaginary field is -(|y'|/d), so that
    # f - u~ = 1 + |y'|/d beyond the wall: L = kappa exactly (polar quadrature / closed form)
    h = 0.1
    d = np.array([0.003, 0.04, 0.11, 0.23, 0.35])
    want = sphverify.laplacian(Polynomial([1.0]), "takeda", op, kern, h, d, Uw=0.0, tol=1e-12)
    got = takeda_coefficient(op, kern, h, d)
    assert np.allclose(got, want, rtol=1e-11, atol=0.0)


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kern", ["gaussian", "gaussian3", "wendland-c2", "quintic-spline"])
def test_linear_field_fluid_part_plus_wall_term(kern, op):
    # f = y, Uw = 0: L_takeda(d) = L_fluid(d) + kappa(d) (f(d) - 0). The fluid part alone is
    # L_takeda with Uw = f(d): then the imaginary field is the constant Uw = f(d) and
    # f(d) - u~ = 0 beyond the wall. Takeda is exact on linear fields: L_takeda = 0, and so
    # L_fluid = -d kappa(d).
    h = 0.1
    d = np.array([0.004, 0.03, 0.09, 0.17, 0.26])
    L = sphverify.laplacian("linear", "takeda", op, kern, h, d, Uw=0.0, tol=1e-12)
    fluid = np.array([sphverify.laplacian("linear", "takeda", op, kern, h, [x], Uw=x, tol=1e-12)[0]
                      for x in d])
    kap = takeda_coefficient(op, kern, h, d)
    scale = 1.0 / h          # |f'| / h: the size of either part
    assert np.all(np.abs(L - (fluid + kap * d)) < 1e-11 * scale)
    assert np.all(np.abs(L) < 1e-11 * scale)
    assert np.all(np.abs(fluid + kap * d) < 1e-11 * scale)
    assert fluid[0] > 0.1 * scale                # the wall term is not negligible


@pytest.mark.parametrize("op", OPS)
def test_any_field_and_wall_velocity(op):
    # the wall term is affine in (f(d) - Uw): L(Uw) - L(Uw = f(d)) = kappa(d) (f(d) - Uw)
    f = Sine(0.7, 5.0, 0.3, offset=0.2)
    h, Uw = 0.08, -0.4
    d = np.array([0.01, 0.05, 0.13, 0.2])
    L = sphverify.laplacian(f, "takeda", op, "wendland-c4", h, d, Uw=Uw, tol=1e-12)
    fluid = np.array([sphverify.laplacian(f, "takeda", op, "wendland-c4", h, [x], Uw=float(f.value(x)),
                                          tol=1e-12)[0] for x in d])
    kap = takeda_coefficient(op, "wendland-c4", h, d)
    scale = np.abs(L) + np.abs(fluid) + 1.0 / h
    assert np.all(np.abs(L - fluid - kap * (f.value(d) - Uw)) < 1e-11 * scale)


# --------------------------------------------------------------------------- discrete image sum
@njit(error_model="numpy")
def _image_sum(kernel, operator_code, h, dx, da, fscale, c, reach):
    """c V sum over the imaginary particles of a fluid particle at da of (1 + d_img/da) w.

    Images of the lattice rows (j + 1/2) dx at x-offsets m dx, with the solver's
    pair weight and open support edge.
    """
    r2_open = reach * reach * (1.0 - EDGE_RTOL)
    mmax = int(reach / dx) + 1
    acc = 0.0
    j = 0
    while True:
        dimg = (j + 0.5) * dx
        dy = da + dimg
        if dy * dy >= r2_open:
            break
        for m in range(-mmax, mmax + 1):
            dxp = m * dx
            r2 = dxp * dxp + dy * dy
            if r2 < r2_open:
                acc += pair_weight(kernel, operator_code, dxp, r2, h, fscale, 0.0) * (1.0 + dimg / da)
        j += 1
    return c * dx * dx * acc


def _discrete(op, kern, h, dx, da):
    o = sphverify.OPERATORS.resolve(op)
    k = sphverify.KERNELS.resolve(kern)
    reach = (k.support if math.isfinite(k.support) else UNBOUNDED_CUTOFF) * h
    return _image_sum(k.record, o.code, h, dx, da, k.norm(2) / h**4, o.prefactor(2), reach)


def _check_near_kappa(rows, y, bottom, top):
    # the discretisation error at dx/h = 0.25: within 2 % of kappa in the two rows next to
    # each wall, and within 2 % of the largest |kappa| everywhere
    kap = bottom + top
    assert np.all(np.abs(rows[:2] / kap[:2] - 1) < 2e-2)
    assert np.all(np.abs(rows[-2:] / kap[-2:] - 1) < 2e-2)
    assert np.all(np.abs(rows - kap) < 2e-2 * np.max(np.abs(kap)))


@pytest.mark.parametrize("op, kern", [("mvt", "gaussian3"), ("mcgvt", "wendland-c2"), ("mcgvt", "gaussian")])
def test_image_sum_is_the_stability_matrix_wall_term(op, kern):
    # The k_x = 0 block of the von Neumann matrix (solver/stability.py, tabulated pair weights)
    # applied to u = 1: fluid pairs cancel, leaving each row's image sums of both walls
    from sphverify.solver.stability import _table_blocks

    h = 0.1
    ch = Channel("takeda", op, kern, h, 0.25, L=2.0, B=1.5)
    kx, mat = next(iter(_table_blocks(ch)))
    assert kx == 0.0
    rows = mat.sum(axis=1)
    y = ch.lattice.y_rows
    mine = np.array([_discrete(op, kern, h, 0.25 * h, yj) + _discrete(op, kern, h, 0.25 * h, 1.5 - yj)
                     for yj in y])
    assert np.allclose(rows, mine, rtol=1e-12, atol=1e-12 * np.max(np.abs(mine)))
    _check_near_kappa(rows, y, *takeda_row_coefficients(ch))


@pytest.mark.slow
@pytest.mark.parametrize("op, kern", [("mvt", "gaussian3"), ("mcgvt", "wendland-c2"), ("mcgvt", "gaussian")])
def test_image_sum_is_the_particle_solvers_wall_term(op, kern):
    # u = 1 everywhere, walls at rest: fluid pairs cancel and the solver's (L u)_a is the
    # image sum of both walls (the particle solver's own loops; slow: compiles them)
    h = 0.1
    ch = Channel("takeda", op, kern, h, 0.25, L=2.0, B=1.5)
    x, _, _ = ch.lattice.fluid()
    Lu, _ = ch.laplacian(x, np.ones(x.size), 0.0, 0.0)
    Lu = Lu.reshape(ch.lattice.ny, ch.lattice.nx)
    y = ch.lattice.y_rows
    mine = np.array([_discrete(op, kern, h, 0.25 * h, yj) + _discrete(op, kern, h, 0.25 * h, 1.5 - yj)
                     for yj in y])
    assert np.allclose(Lu, mine[:, None], rtol=1e-12, atol=1e-12 * np.max(np.abs(mine)))
    _check_near_kappa(Lu[:, 0], y, *takeda_row_coefficients(ch))


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kern", KERNEL_IDS)
def test_image_sum_converges_to_kappa_at_second_order(kern, op):
    # dx -> 0 at fixed h: lattice rows at (j + 1/2) dx with dx = h/n, n odd, keep d = h/2 and
    # 3h/2 on a row. The x-sum is spectrally accurate, the depth sum is a midpoint rule: O(dx^2)
    h = 1.0
    ns = np.array([9, 17, 33, 65])
    for da in (0.5, 1.5):
        if da >= sphverify.KERNELS.resolve(kern).support:
            continue
        kap = float(takeda_coefficient(op, kern, h, da))
        err = np.array([abs(_discrete(op, kern, h, h / n, da) / kap - 1) for n in ns])
        fit = sphverify.observed_order(h / ns, err)
        # gaussian3: F jumps at 3h, so lattice points entering the disk add a noisy O(dx^2) part
        slack = 0.3 if kern == "gaussian3" else 0.1
        assert abs(fit.order - 2.0) < slack, (da, err, fit.order)
        assert err[-1] < 5e-3


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("da", [0.5, 1.5])
def test_image_sum_leading_error_is_the_midpoint_rule(op, da):
    # Untruncated Gaussian: the x-sum is exact to e^{-(pi h/dx)^2}, and the depth sum of
    # G(delta) = c (1 + delta/d) A(d + delta), A the x'-integrated weight, is a midpoint rule,
    # Euler-Maclaurin: sum - integral = (dx^2/24) G'(0) + O(dx^4), G'(0) = c (A(d)/d + A'(d)).
    # A from the line-quadrature module; A'_mvt = -2 eta A / h^2, A'_mcgvt = 2 erfc(eta/h) / h^4.
    h = 1.0
    o = sphverify.OPERATORS.resolve(op)
    A = line_weight(o.code, da, h)
    dA = -2.0 * da * A / h**2 if op == "mvt" else 2.0 * math.erfc(da / h) / h**4
    lead = o.prefactor(2) * (A / da + dA) / 24.0
    kap = float(takeda_coefficient(op, "gaussian", h, da))
    n = 65
    dx = h / n
    got = (_discrete(op, "gaussian", h, dx, da) - kap) / dx**2
    assert abs(got / lead - 1) < 2e-3


# --------------------------------------------------------------------------- properties, inputs
@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("kern", KERNEL_IDS)
def test_negative_inside_and_zero_beyond_the_support(kern, op):
    k = sphverify.KERNELS.resolve(kern)
    h = 0.2
    R = k.support if math.isfinite(k.support) else UNBOUNDED_CUTOFF
    inside = np.linspace(0.01, 0.99, 15) * R * h
    assert np.all(takeda_coefficient(op, kern, h, inside) < 0)
    if math.isfinite(k.support):
        beyond = np.array([1.0, 1.0 + 1e-12, 1.5, 10.0]) * R * h
        assert np.all(takeda_coefficient(op, kern, h, beyond) == 0.0)
    else:   # the Gaussian: below 1e-12 of the scale c sigma / h^2 beyond the solver's 6h
        tail = takeda_coefficient(op, kern, h, np.array([6.0, 7.0, 20.0]) * h)
        assert np.all(np.abs(tail) < 1e-12 * _scale(op, kern, h))


@pytest.mark.parametrize("op", OPS)
def test_scaling_with_h(op):
    # kappa(d; h) = K(d/h) c sigma / h^2
    d = np.array([0.02, 0.1, 0.3])
    assert np.allclose(takeda_coefficient(op, "quintic-spline", 0.2, d),
                       takeda_coefficient(op, "quintic-spline", 0.05, d / 4) / 16, rtol=1e-13, atol=0)


def test_shapes_and_models():
    k = takeda_coefficient("mvt", "gaussian3", 0.1, 0.05)
    assert isinstance(k, np.ndarray) and k.shape == ()
    d = np.linspace(0.01, 0.2, 12).reshape(3, 4)
    out = takeda_coefficient(sphverify.OPERATORS.resolve("mcgvt"), sphverify.KERNELS.resolve("gaussian3"), 0.1, d)
    assert out.shape == (3, 4)
    assert np.array_equal(out.ravel(), takeda_coefficient("mcgvt", "gaussian3", 0.1, d.ravel()))


@pytest.mark.parametrize("kwargs, match", [
    (dict(d=0.0), "`d`"),
    (dict(d=[0.1, -0.1]), "`d`"),
    (dict(d=[0.1, np.nan]), "`d`"),
    (dict(h=0.0), "`h`"),
    (dict(h=-1.0), "`h`"),
    (dict(operator="morris"), "operator"),
    (dict(kernel="gauss"), "kernel"),
    (dict(tol=0.0), "`tol`"),
    (dict(tol=1.0), "`tol`"),
])
def test_input_errors(kwargs, match):
    args = dict(operator="mvt", kernel="gaussian3", h=0.1, d=[0.05])
    tol = kwargs.pop("tol", 1e-12)
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        takeda_coefficient(args["operator"], args["kernel"], args["h"], args["d"], tol=tol)
