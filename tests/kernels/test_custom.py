"""sphverify.kernels.custom: tables against the user's functions, quadrature and finite differences;
a custom Wendland C2 against the built-in one at every level; PySPH's cut Gaussian; bad input."""
import math
import re

import mpmath as mp
import numpy as np
import pytest

import sphverify
from sphverify.errors import InputError
from sphverify.kernels import KERNELS, CustomKernel, custom
from sphverify.kernels import _jit as kjit
from sphverify.kernels.custom import TOLERANCE


# ----------------------------------------------------------------------------- kernels written here
def wendland_c2(q):
    """Wendland psi_{3,1} from its textbook formula (Wendland 1995; Dehnen & Aly 2012, table 1)."""
    return (1.0 - 0.5 * q) ** 4 * (2.0 * q + 1.0)


def wendland_c2_dw(q):
    return -5.0 * q * (1.0 - 0.5 * q) ** 3


def pysph_gaussian(q):
    """PySPH's ``Gaussian``: e^{-q^2}, cut at q = 3, neither shifted nor renormalised for the cut."""
    return np.exp(-q * q)


def pysph_gaussian_dw(q):
    return -2.0 * q * np.exp(-q * q)


def scalar_cubic(q, c=1.0):
    """The M4 cubic spline stretched by c (pieces change at q = c), written for a scalar q."""
    q = q / c
    if q < 1.0:
        return 1.0 - 1.5 * q * q + 0.75 * q**3
    return 0.25 * (2.0 - q) ** 3


def _wc2():
    return custom(wendland_c2, 2.0, dw=wendland_c2_dw, id="my-wendland-c2")


def _pysph():
    return custom(pysph_gaussian, 3.0, dw=pysph_gaussian_dw, norm=1.0 / math.pi, id="pysph-gaussian")


Q = np.random.default_rng(7).uniform(0.0, 1.0, 20_001)


# ----------------------------------------------------------------------------- tables
@pytest.mark.parametrize("make, w, dw, support", [(_wc2, wendland_c2, wendland_c2_dw, 2.0),
                                                  (_pysph, pysph_gaussian, pysph_gaussian_dw, 3.0)])
def test_tables_match_the_users_functions(make, w, dw, support):
    k = make()
    q = Q * support
    q[0] = 0.0
    for got, want in ((k.shape(q), w(q)), (k.shape_derivative(q), dw(q))):
        assert np.max(np.abs(got - want)) <= TOLERANCE * np.max(np.abs(want))
    inner = q > 0
    want = dw(q[inner]) / q[inner]
    assert np.max(np.abs(k.shape_derivative_over_q(q[inner]) - want)) <= TOLERANCE * np.max(np.abs(want))
    # w'(q)/q at q = 0 is the limit w''(0): -5 for the Wendland C2, -2 for the Gaussian
    assert k.shape_derivative_over_q(0.0) == pytest.approx(-5.0 if support == 2.0 else -2.0, rel=1e-13)
    # the open support: nothing at or beyond it
    assert k.shape(support) == k.shape_derivative(support + 0.1) == k.shape_derivative_over_q(support) == 0.0
    assert np.isnan(k.shape(np.nan))


def test_compiled_dispatch_is_one_specialisation_for_every_kernel():
    """Built-in and user kernels share one record type: the dispatchers compile once."""
    kernels = [*KERNELS, _wc2(), _pysph(), custom(lambda q: (1 - q * q / 4) ** 3, 2.0, id="another")]
    for k in kernels:
        for q in (0.0, 0.7, 1.9):
            assert kjit.shape(k.record, q) == k.shape(q)
            assert kjit.shape_derivative_over_q(k.record, q) == k.shape_derivative_over_q(q)
    assert len(kjit.shape.signatures) == 1 and len(kjit.shape_derivative_over_q.signatures) == 1


def _central(f, q, e):
    """Fourth-order central difference of f at q with step e (written here, sharing nothing)."""
    return (f(q - 2 * e) - 8 * f(q - e) + 8 * f(q + e) - f(q + 2 * e)) / (12 * e)


@pytest.mark.parametrize("w, dw, support", [(wendland_c2, wendland_c2_dw, 2.0),
                                            (pysph_gaussian, pysph_gaussian_dw, 3.0)])
def test_without_dw_the_derivative_is_differentiated_spectrally(w, dw, support):
    """The accuracy the module notes state: w' to 1e-11 of max|w'|, w'/q to 1e-11 beyond the
    first panel (q >= 0.25) and to 2e-9 on it; and it agrees with finite differences of w."""
    k = custom(w, support)
    q = Q * support * 0.999
    dmax = np.max(np.abs(dw(q)))
    assert np.max(np.abs(k.shape_derivative(q) - dw(q))) <= 1e-11 * dmax
    far, near = q >= 0.25, (q > 0) & (q < 0.25)
    dwq = lambda x: dw(x) / x       # noqa: E731
    scale = abs(float(k.shape_derivative_over_q(1e-9)))
    assert np.max(np.abs(k.shape_derivative_over_q(q[far]) - dwq(q[far]))) <= 1e-11 * scale
    assert np.max(np.abs(k.shape_derivative_over_q(q[near]) - dwq(q[near]))) <= 2e-9 * scale
    qf = np.linspace(0.05, support - 0.05, 97)
    fd = _central(w, qf, 1e-3)                # truncation ~ e^4 w^(5) / 30 < 1e-10
    assert np.max(np.abs(k.shape_derivative(qf) - fd)) <= 1e-9 * dmax


# ----------------------------------------------------------------------------- normalisation
def _mp_sigma(f, support, d, breaks=()):
    c = {1: 2, 2: 2 * mp.pi, 3: 4 * mp.pi}[d]
    with mp.workdps(30):
        return float(1 / (c * mp.quad(lambda q: f(q) * q ** (d - 1), [0, *breaks, support])))


def test_norms_against_mpmath_quadrature():
    cases = [
        (custom(wendland_c2, 2.0), lambda q: (1 - q / 2) ** 4 * (2 * q + 1), 2.0, ()),
        (custom(pysph_gaussian, 3.0), lambda q: mp.exp(-q * q), 3.0, ()),
        (custom(scalar_cubic, 2.0, breakpoints=(1.0,)),
         lambda q: 1 - 1.5 * q**2 + 0.75 * q**3 if q < 1 else 0.25 * (2 - q) ** 3, 2.0, (1,)),
    ]
    for kern, f, support, breaks in cases:
        for d in (1, 2, 3):
            assert kern.norm(d) == pytest.approx(_mp_sigma(f, support, d, breaks), rel=1e-14), (kern.id, d)
    # the textbook values of the Wendland C2 and the cubic spline
    assert cases[0][0].norm(2) == pytest.approx(7 / (4 * math.pi), rel=1e-14)
    assert cases[2][0].norm(2) == pytest.approx(10 / (7 * math.pi), rel=1e-14)


def test_given_norms_are_kept_and_cover_only_their_dims():
    k = custom(pysph_gaussian, 3.0, norm={2: 1 / math.pi, 3: math.pi ** -1.5})
    assert k.norm(2) == 1 / math.pi and k.norm(3) == math.pi ** -1.5
    with pytest.raises(InputError, match="`norm`"):
        k.norm(1)
    assert _pysph().sigma == {2: 1 / math.pi}


# ----------------------------------------------------------------------------- PySPH's cut Gaussian
def test_pysph_cut_gaussian_is_not_renormalised_for_the_cut():
    """Its 2-D integral is 1 - e^{-9} (not 1, as gaussian3's is) and its value jumps by e^{-9} at q = 3."""
    k = _pysph()
    h = 0.1
    with mp.workdps(25):      # the integral of the kernel's own W (tables), by mpmath
        integral = 2 * mp.pi * mp.quad(lambda s: float(k.w(float(s), h)) * s, [0, h, 2 * h, 3 * h])
    assert float(integral) == pytest.approx(1 - math.exp(-9), rel=1e-13)
    assert k.shape(3 - 1e-12) == pytest.approx(math.exp(-9), rel=1e-10) and k.shape(3.0) == 0.0
    g3 = KERNELS.resolve("gaussian3")
    assert g3.shape(3 - 1e-12) < 1e-10       # the built-in one is shifted to vanish there


def _mp_mvt_asm(f, y, sigma, dwq, support=3.0):
    """MVT continuous Laplacian, h = 1, of u = f(y) next to a GP-ASM wall (u~(y') = -f(-y'), Uw = 0):

    L(y) = 2 sigma int_0^S int_0^{2 pi} (f(y) - u~(y + s sin t)) w'(s)/s s dt ds (written here).
    """
    def ext(yp):
        return f(yp) if yp >= 0 else -f(-yp)

    def inner(s):
        brk = [0, 2 * mp.pi]
        if s > y:             # the circle crosses the wall where sin t = -y/s
            a = mp.asin(y / s)
            brk = [0, mp.pi + a, 2 * mp.pi - a, 2 * mp.pi]
        return mp.quad(lambda t: f(y) - ext(y + s * mp.sin(t)), brk) * dwq(s) * s

    with mp.workdps(20):
        pts = sorted({0, y, 1, 2, support} if y < support else {0, 1, 2, support})
        return float(2 * sigma * mp.quad(inner, pts))


@pytest.mark.parametrize("field, f", [("quadratic", lambda y: y * y / 2), ("linear", lambda y: y)])
def test_pysph_cut_gaussian_continuous_laplacian_against_mpmath(field, f):
    k = _pysph()
    ys = np.array([0.25, 1.0, 2.2, 3.5])
    L = sphverify.laplacian(field, "gp-asm", "mvt", k, 1.0, ys, tol=1e-13)
    ref = np.array([_mp_mvt_asm(f, float(y), 1 / mp.pi, lambda s: -2 * mp.exp(-s * s)) for y in ys])
    assert np.max(np.abs(L - ref)) <= 1e-11
    if field == "quadratic":      # beyond the support, for y^2/2: -pi sigma int_0^3 q^2 w' dq = 1 - 10 e^{-9}
        assert L[-1] == pytest.approx(1 - 10 * math.exp(-9), rel=1e-12)


# ----------------------------------------------------------------------------- consistency with the built-in
def _rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def test_custom_wendland_c2_gives_the_builtins_continuous_laplacian():
    """Consistency check across two independent implementations of one kernel (the built-in
    formulas and the tables of the textbook formula written here)."""
    k = _wc2()
    y = np.linspace(0.0, 2.5, 11) * 0.1
    for wall in ("gp-asm", "gp-u0m", "takeda", "ffp"):
        for op in ("mvt", "mcgvt"):
            for field in ("quadratic", "sine"):
                a = sphverify.laplacian(field, wall, op, k, 0.1, y)
                b = sphverify.laplacian(field, wall, op, "wendland-c2", 0.1, y)
                assert _rel(a, b) <= 1e-12, (wall, op, field)
    from sphverify.operators.takeda_kappa import takeda_coefficient

    assert _rel(takeda_coefficient("mvt", k, 0.1, y[1:]), takeda_coefficient("mvt", "wendland-c2", 0.1, y[1:])) <= 1e-12


def test_custom_wendland_c2_gives_the_builtins_discrete_sums():
    """Consistency check: the particle solver's evaluation, the scattered operator and the
    protocol's reference operator, custom vs built-in Wendland C2."""
    from sphverify.solver._step_jit import evaluate
    from sphverify.solver.discrete import Channel
    from sphverify.solver.scattered import scattered_laplacian
    from sphverify.verification.operator_case import operator_case
    from sphverify.verification.operator_check import ReferenceOperator

    k = _wc2()
    for wall in ("gp-asm", "ffp", "takeda"):
        outs = []
        for kern in (k, "wendland-c2"):
            ch = Channel(wall, "mvt", kern, 0.05, 0.5)
            x, y, _ = ch.lattice.fluid()
            out, flux = np.empty(y.size), np.zeros(2)
            evaluate(x, y, np.sin(3 * y), ch.ffp, ch.geometry, ch.pair, ch.walls(0.0, 0.0), out, flux)
            outs.append((out, flux))
        assert _rel(outs[0][0], outs[1][0]) <= 1e-12 and _rel(outs[0][1], outs[1][1]) <= 1e-12, wall
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-1, 1, 400), rng.uniform(0.01, 0.99, 400)
    a = scattered_laplacian("quadratic", "gp-asm", "mvt", k, 0.1, 0.5, x, y)
    b = scattered_laplacian("quadratic", "gp-asm", "mvt", "wendland-c2", 0.1, 0.5, x, y)
    assert _rel(a, b) <= 1e-12
    ca, cb = operator_case("sine", kernel=k, h=0.05), operator_case("sine", kernel="wendland-c2", h=0.05)
    for wall, op in (("gp-asm", "mcgvt"), ("ffp", "mvt")):
        assert _rel(ReferenceOperator(wall, op)(ca), ReferenceOperator(wall, op)(cb)) <= 1e-12


@pytest.mark.parametrize("solver", ["rows", "particles"])
def test_custom_wendland_c2_gives_the_builtins_solver_run(solver):
    k = _wc2()
    a = sphverify.simulate("couette", "gp-u0m", "mvt", kernel=k, h=0.1, t_end=0.02, start="rest", solver=solver)
    b = sphverify.simulate("couette", "gp-u0m", "mvt", kernel="wendland-c2", h=0.1, t_end=0.02, start="rest",
                           solver=solver)
    assert a.steps == b.steps and a.kernel == "my-wendland-c2"
    assert _rel(a.u, b.u) <= 1e-12 and _rel(a.kinetic_energy, b.kinetic_energy) <= 1e-12


# ----------------------------------------------------------------------------- pieces
def kinked(q):
    """e^{-q^2} for q < 1.1, then e^{-1.21} (2.1 - q)^2: continuous, its slope jumps at q = 1.1."""
    q = np.asarray(q, dtype=float)
    return np.where(q < 1.1, np.exp(-q * q), math.exp(-1.21) * (2.1 - q) ** 2)


def test_breakpoints_split_the_tables_and_an_undeclared_kink_is_refused():
    c = 1.1                                  # pieces change at q = 1.1: not on a panel edge
    k = custom(lambda q: scalar_cubic(q, c), 2 * c, breakpoints=(c,))
    cubic = KERNELS.resolve("cubic-spline")
    q = Q * 2 * c
    assert np.max(np.abs(k.shape(q) - cubic.shape(q / c))) <= 1e-13
    assert np.max(np.abs(k.shape_derivative(q) - cubic.shape_derivative(q / c) / c)) <= 1e-11
    ok = custom(kinked, 2.1, breakpoints=(1.1,))
    q = Q * 2.1
    assert np.max(np.abs(ok.shape(q) - kinked(q))) <= TOLERANCE
    with pytest.raises(InputError, match="`breakpoints`") as err:
        custom(kinked, 2.1)
    assert "`w`" in str(err.value) and re.search(r"near q = 1\.(1|0999)", str(err.value))


def test_a_kernel_is_accepted_wherever_kernel_ids_are():
    k = _pysph()
    assert KERNELS.resolve(k, "kernel") is k and isinstance(k, CustomKernel)
    assert k.radius(0.1) == pytest.approx(0.3) and k.code == 6
    assert "pysph-gaussian" in repr(k)


# ----------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, name", [
    (dict(w=3.0, support=2.0), "`w`"),
    (dict(w=wendland_c2, support=2.0, dw="no"), "`dw`"),
    (dict(w=lambda q: np.full_like(q, np.nan), support=2.0), "`w`"),
    (dict(w=lambda q: -wendland_c2(q), support=2.0), "`w`"),            # negative normalisation
    (dict(w=lambda q: np.exp(-q), support=3.0), "`w`"),                 # w'(0) != 0
    (dict(w=wendland_c2, support=2.0, dw=lambda q: 2 * wendland_c2_dw(q)), "`dw`"),
    (dict(w=wendland_c2, support=0.0), "`support`"),
    (dict(w=wendland_c2, support=-1.0), "`support`"),
    (dict(w=wendland_c2, support=math.inf), "`support`"),
    (dict(w=wendland_c2, support="2"), "`support`"),
    (dict(w=wendland_c2, support=2.0, norm={4: 1.0}), "`norm`"),
    (dict(w=wendland_c2, support=2.0, norm={2: -1.0}), "`norm`"),
    (dict(w=wendland_c2, support=2.0, norm="x"), "`norm`"),
    (dict(w=wendland_c2, support=2.0, breakpoints=(2.5,)), "`breakpoints`"),
    (dict(w=wendland_c2, support=2.0, breakpoints=(1.0, 0.5)), "`breakpoints`"),
    (dict(w=wendland_c2, support=2.0, id=""), "`id`"),
])
def test_bad_input_is_refused_naming_the_argument(kwargs, name):
    with pytest.raises(InputError) as err:
        custom(**kwargs)
    assert name in str(err.value)
