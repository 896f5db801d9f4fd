"""Property-based tests of the paper's claims about the wall models (hypothesis).

Each property reports its worst case through ``hypothesis.target``.
"""
import math

import numpy as np
from hypothesis import given, settings, target
from hypothesis import strategies as st
from scipy.integrate import quad

import sphverify
from sphverify import KERNELS, OPERATORS
from sphverify.verification.strategies import (affine_no_slip_fields, kernel_ids, no_slip_fields,
                                               operator_ids, wall_probes)

H = st.sampled_from([0.02, 0.05, 0.1, 0.3])


TOL = 1e-10   # the accuracy bound, relative to _scale


def _scale(field, h, kid, y=0.0):
    """|f'(0)|/h + max|f''| over the support, plus the round-off floor of the integrand.

    The floor 1e-6 max|f| / h^2 is what double precision can resolve: each value of
    f carries eps |f| of error and the operator's weights integrate to O(1/h^2).
    """
    reach = y + min(KERNELS.resolve(kid).support, 9.0) * h
    t = np.linspace(-reach, reach, 513)
    return max(abs(float(field.d1(0.0))) / h + float(np.max(np.abs(field.d2(t[t >= 0]))))
               + 1e-6 * float(np.max(np.abs(field.value(t)))) / h**2, np.finfo(float).tiny)


@st.composite
def no_slip_cases(draw):
    h = draw(H, label="h")
    field, Uw = draw(no_slip_fields(h=h))
    return field, Uw, h, draw(kernel_ids, label="kernel"), draw(operator_ids, label="operator")


@given(no_slip_cases())
def test_gp_asm_laplacian_vanishes_at_the_wall_for_every_no_slip_field(case):
    field, Uw, h, kid, op = case
    got = sphverify.laplacian(field, "gp-asm", op, kid, h, [0.0], Uw)[0]
    rel = abs(got) / _scale(field, h, kid)
    target(rel, label="|L(0)| / scale")
    assert rel < TOL


@given(affine_no_slip_fields(), wall_probes(), operator_ids)
def test_gp_asm_and_takeda_are_exact_and_equal_for_every_affine_no_slip_field(fu, probe, op):
    field, Uw = fu
    kid, h, y = probe
    asm = sphverify.laplacian(field, "gp-asm", op, kid, h, [y], Uw)[0]
    tak = sphverify.laplacian(field, "takeda", op, kid, h, [y], Uw)[0]
    scale = _scale(field, h, kid, y)
    target(max(abs(asm), abs(tak)) / scale, label="|L| / scale")
    assert abs(asm) < TOL * scale and abs(tak) < TOL * scale
    assert abs(asm - tak) < TOL * scale


def _wall_integral(field, Uw, op_id, kid, h, y, atol):
    """c * int_{y'<0} (u~_asm - u~_u0m) g (1/s) dW/ds dA by nested scipy quadrature."""
    k = KERNELS.resolve(kid)
    c = OPERATORS.resolve(op_id).prefactor(2)
    R = min(k.support, 9.0) * h
    mcg = op_id == "mcgvt"

    def line(eta):               # 2 * int_0^X g K dx at vertical offset eta
        X2 = R * R - eta * eta
        if X2 <= 0:
            return 0.0
        X = math.sqrt(X2)
        pts = [math.sqrt(b * b * h * h - eta * eta) for b in k.breakpoints if b * h > abs(eta)]
        g = (lambda x: x * x / (x * x + eta * eta)) if mcg else (lambda x: 1.0)
        val = quad(lambda x: g(x) * float(k.dwds_over_s(math.hypot(x, eta), h)), 0.0, X,
                   points=pts or None, epsabs=1e-14 / h**3, epsrel=1e-12, limit=200)[0]
        return 2.0 * val

    lo = y - R
    if lo >= 0:
        return 0.0
    pts = [y - b * h for b in k.breakpoints if lo < y - b * h < 0]
    val = quad(lambda yp: (2.0 * Uw - float(field.value(-yp)) - Uw) * line(yp - y), lo, 0.0,
               points=pts or None, epsabs=atol, epsrel=1e-11, limit=200)[0]
    return c * val


@settings(max_examples=15)
@given(no_slip_cases(), st.floats(0.0, 2.5))
def test_u0m_minus_asm_equals_the_wall_integral_of_the_extension_difference(case, q):
    # L_u0m - L_asm = c int_{y'<0} (u~_asm(y') - u~_u0m(y')) g (1/s) dW/ds dA: the fluid parts cancel
    field, Uw, h, kid, op = case
    y = q * h
    diff = (sphverify.laplacian(field, "gp-u0m", op, kid, h, [y], Uw)[0]
            - sphverify.laplacian(field, "gp-asm", op, kid, h, [y], Uw)[0])
    scale = _scale(field, h, kid, y)
    ref = _wall_integral(field, Uw, op, kid, h, y, atol=1e-3 * TOL * scale)
    target(abs(diff - ref) / scale, label="identity error / scale")
    assert abs(diff - ref) < TOL * scale


@st.composite
def pairs_of_fields(draw):
    h = draw(H, label="h")
    f1, _ = draw(no_slip_fields(h=h))
    f2, _ = draw(no_slip_fields(h=h))
    Uw1 = draw(st.floats(-3, 3), label="Uw1")
    Uw2 = draw(st.floats(-3, 3), label="Uw2")
    a = draw(st.floats(-2, 2), label="a")
    b = draw(st.floats(-2, 2), label="b")
    return f1, f2, Uw1, Uw2, a, b, h


@given(pairs_of_fields(), kernel_ids, operator_ids,
       st.sampled_from(["gp-asm", "gp-u0m", "ffp", "takeda", "none"]))
def test_operators_are_linear_in_the_pair_field_and_wall_velocity(fields, kid, op, wall):
    f1, f2, Uw1, Uw2, a, b, h = fields
    y = np.array([0.013, 0.4, 1.1, 2.3]) * h      # y > 0: Takeda is defined with slip too
    L = lambda f, Uw: sphverify.laplacian(f, wall, op, kid, h, y, Uw)
    lhs = L(a * f1 + b * f2, a * Uw1 + b * Uw2)
    rhs = a * L(f1, Uw1) + b * L(f2, Uw2)
    slip = abs(a * (f1.value(0.0) - Uw1)) + abs(b * (f2.value(0.0) - Uw2))
    scale = (abs(a) + abs(b)) * (_scale(f1, h, kid, y[-1]) + _scale(f2, h, kid, y[-1])) \
        + slip / (h * y[0])
    err = float(np.max(np.abs(lhs - rhs))) / max(scale, np.finfo(float).tiny)
    target(err, label="linearity error / scale")
    assert err < TOL


@given(no_slip_cases(), st.floats(-50, 50), st.sampled_from(["gp-asm", "gp-u0m", "takeda", "none"]))
def test_adding_a_constant_to_field_and_wall_velocity_changes_nothing(case, shift, wall):
    field, Uw, h, kid, op = case
    y = np.array([0.0, 0.3, 1.7]) * h
    base = sphverify.laplacian(field, wall, op, kid, h, y, Uw)
    shifted = field + sphverify.fields.Polynomial([shift])
    # Uw + shift rounds differently from f(0) + shift; keep the pair exactly no-slip
    moved = sphverify.laplacian(shifted, wall, op, kid, h, y, float(shifted.value(0.0)))
    scale = _scale(field, h, kid, y[-1]) + 1e-6 * abs(shift) / h**2
    err = float(np.max(np.abs(base - moved))) / scale
    target(err, label="shift error / scale")
    assert err < TOL
