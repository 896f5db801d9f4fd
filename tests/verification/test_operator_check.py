"""verify_operator: recognises sphverify's own operators, names broken ones, refuses bad input.

(The lead wires ``sphverify.verify_operator`` at the merge; until then it is imported from
``sphverify.verification.operator_check``.)
"""
import json
import math

import numpy as np
import pytest

from sphverify.errors import InputError
from sphverify.kernels import custom
from sphverify.verification.operator_case import operator_case
from sphverify.verification.operator_check import (MATCH_TOL, MODELS, REFERENCE_WALLS, OperatorAssertionError,
                                                   OperatorError, ReferenceOperator, verify_operator)

LADDER = (0.1, 0.05, 0.025)


def _label(w, o):
    return f"{w} × {o}"


#: The classes of models equal on this lattice for the fields (linear, quadratic, sine), written out:
#: ffp and gp-u0m put the same sources at the same places with the same velocity Uw.
def _expected_class(wall, op):
    if wall in ("ffp", "gp-u0m"):
        return {_label("ffp", op), _label("gp-u0m", op)}
    return {_label(wall, op)}


#: The second kernel of the recognition test: a user kernel (``sphverify.kernels.custom``), PySPH's
#: Gaussian cut at 3h and normalised as PySPH does (1/(pi h^2), not renormalised for the cut).
PYSPH_GAUSSIAN = custom(lambda q: np.exp(-q * q), 3.0, dw=lambda q: -2.0 * q * np.exp(-q * q), norm=1.0 / math.pi,
                        id="pysph-gaussian")


@pytest.mark.parametrize("kernel", ["wendland-c2", PYSPH_GAUSSIAN], ids=["wendland-c2", "custom-pysph-gaussian"])
@pytest.mark.parametrize("periodic", [False, True])
def test_every_reference_is_recognised_as_itself(kernel, periodic):
    """Every wall x operator, a built-in and a custom kernel, open and periodic strips."""
    for wall, op in MODELS:
        rep = verify_operator(ReferenceOperator(wall, op, probes_only=True), kernel=kernel, periodic=periodic,
                              Uw=0.5)
        b = rep.behaves_like
        cls = _expected_class(wall, op)
        assert b.matched and b.label in cls and b.deviation <= 1e-10, (wall, op, b.describe())
        assert {lab for lab, d in b.deviations.items() if d <= 1e-10} == cls, (wall, op)
        assert set(b.equivalent) == cls
        assert rep.fluid.matched and rep.fluid.operator == op and abs(rep.fluid.factor - 1) <= 1e-10
        assert rep.fluid.eta2 == 0.0 and not rep.fluid.has_factor
        rep.assert_behaves_like(wall, operator=op)


def test_open_and_periodic_strips_give_the_same_probe_values():
    for kernel in ("wendland-c2", "gaussian"):
        a = operator_case("sine", kernel=kernel, h=0.05, Uw=0.2)
        b = operator_case("sine", kernel=kernel, h=0.05, Uw=0.2, periodic=True)
        assert np.array_equal(a.fluid.y[a.probe], b.fluid.y[b.probe])
        for wall, op in MODELS:
            la = ReferenceOperator(wall, op, probes_only=True)(a)[a.probe]
            lb = ReferenceOperator(wall, op, probes_only=True)(b)[b.probe]
            assert np.max(np.abs(la - lb)) <= 1e-13 * (np.pi / 0.05 + np.pi**2), (kernel, wall, op)


def test_equivalences_on_one_field_are_listed():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2")
    assert _label("takeda", "mvt") in rep.behaves_like.equivalent_on["linear"]
    assert _label("takeda", "mvt") not in rep.behaves_like.equivalent_on["sine"]
    assert any("on linear alone" in n for n in rep.notes)


def test_verdicts_shear_defect_and_profile_of_the_known_models():
    asm = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2")
    u0m = verify_operator(ReferenceOperator("gp-u0m", "mvt", probes_only=True), kernel="wendland-c2")
    v = asm.verdict("linear")
    assert v.behaviour == "converges" and v.order == math.inf          # exact, not "diverging like 1/h"
    assert asm.shear_defect("linear", 0.05) == 0.0
    assert asm.shear_defect("quadratic", 0.05) is None
    asm.assert_verdict("linear", "converges", order=math.inf)
    asm.assert_verdict("quadratic", "stagnates")
    u0m.assert_verdict("linear", "diverges", order=1.0, tol=1e-6)
    assert u0m.shear_defect("linear", 0.025) == pytest.approx(0.49959963941942, abs=1e-12)
    y, L, exact = u0m.profile("linear", 0.05 * (1 + 1e-13))       # h matched within 1e-12 relative
    assert y[0] == pytest.approx(0.0125) and np.all(exact == 0.0) and L[0] > 0
    with pytest.raises(InputError, match="`h`"):
        u0m.profile("linear", 0.07)
    with pytest.raises(InputError, match="`field`"):
        u0m.verdict("couette")
    rates = u0m.norms["linear"]["rates"]
    assert rates["linf"].order == pytest.approx(-1.0, abs=1e-9)
    assert rates["l1"].order == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(OperatorAssertionError, match="deviation from gp-asm"):
        u0m.assert_behaves_like("gp-asm", operator="mvt")
    with pytest.raises(OperatorAssertionError, match="stagnates, expected converges"):
        asm.assert_verdict("quadratic", "converges")


def test_renderings():
    rep = verify_operator(ReferenceOperator("takeda", "mcgvt", probes_only=True), kernel="wendland-c2",
                          h=(0.1, 0.05))
    s = str(rep)
    assert s.startswith("[OK]") and "takeda × mcgvt" in s and "shear defect" in s
    md = rep.to_markdown()
    assert "| model | deviation | note |" in md
    data = json.loads(rep.to_json())
    assert data["behaves_like"]["wall"] == "takeda" and data["fields"]["sine"]["runs"][0]["h"] == 0.1
    assert "<table>" in rep._repr_html_()


# ----------------------------------------------------------------------------- broken operators
def _sum_of(*terms):
    """An operator that returns sum_k a_k * (reference k), each (a_k, wall, operator)."""
    refs = [(a, ReferenceOperator(w, o, probes_only=True)) for a, w, o in terms]

    def op(case):
        return sum(a * r(case) for a, r in refs)

    return op


def _wrong_depth(case):
    """MVT with ASM ghosts one dx too deep (at -(y_b + dx)): a brute-force numpy sum (wendland-c2)."""
    h, dx = case.h, case.dx
    out = np.zeros(len(case.fluid))
    fx, fy, fu, V = case.fluid.x, case.fluid.y, case.fluid.u, case.fluid.volume
    R = case.radius
    for a in case.probe:
        tot = 0.0
        for sx, sy, su in ((fx, fy, fu), (fx, -fy - dx, 2 * case.Uw - fu)):
            r = np.hypot(fx[a] - sx, fy[a] - sy)
            m = (r > 0) & (r < R * (1 - 1e-12))
            q = r[m] / h
            F = 7 / (4 * np.pi) / h**4 * (-5.0) * (1 - q / 2) ** 3
            tot += np.sum(V[m] * (fu[a] - su[m]) * F)
        out[a] = 2 * tot
    return out


def test_broken_operators_are_told_apart_at_a_glance():
    kw = dict(kernel="wendland-c2", h=LADDER)
    nu = 0.0317
    factor = verify_operator(_sum_of((nu, "gp-asm", "mvt")), **kw)
    assert factor.fluid.has_factor and factor.fluid.factor == pytest.approx(nu, rel=1e-10)
    assert str(factor).startswith("[!!]") and "if c is your ν, return L" in str(factor)
    assert factor.behaves_like.label == "gp-asm × mvt" and factor.behaves_like.matched   # after dividing by c
    with pytest.raises(OperatorAssertionError, match="c·L"):
        factor.assert_behaves_like("gp-asm", operator="mvt")

    missing = verify_operator(_sum_of((1.0, "truncated", "mvt")), **kw)
    assert missing.behaves_like.wall == "truncated" and any("NO WALL TERM" in n for n in missing.notes)
    assert str(missing).startswith("[OK]") is False
    assert missing.effective_wall is None and missing.wall_term is None     # it matched: nothing to fit

    sign = verify_operator(_sum_of((2.0, "truncated", "mvt"), (-1.0, "gp-asm", "mvt")), **kw)   # wall term negated
    assert not sign.behaves_like.matched and sign.behaves_like.deviation > 0.1
    assert str(sign).startswith("[!!]") and "matches no built-in model" in str(sign)
    assert sign.verdict("linear").behaviour == "diverges"
    t = sign.wall_term
    assert (t.wall, t.operator) == ("gp-asm", "mvt") and t.factor == pytest.approx(-1.0, abs=1e-10)
    assert t.deviation <= MATCH_TOL and "a sign error in the wall term" in str(sign)

    deep = verify_operator(_wrong_depth, **kw)
    assert not deep.behaves_like.matched and str(deep).startswith("[!!]")
    assert deep.fluid.matched and deep.fluid.operator == "mvt"            # the bulk is right: the wall is not
    assert deep.verdict("linear").behaviour == "diverges"
    e = deep.effective_wall                                                 # ghosts one dx deep: plane at -dx/2
    assert (e.wall, e.operator) == ("gp-asm", "mvt") and e.position == pytest.approx(-0.25, abs=1e-8)
    assert e.deviation <= 1e-8 and "EFFECTIVE WALL" in str(deep)
    good = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), **kw)
    assert str(good).startswith("[OK]")


def test_mcgvt_and_eta2_are_identified():
    rep = verify_operator(ReferenceOperator("gp-asm", "mcgvt", probes_only=True), kernel="wendland-c2", eta2=0.0)
    assert rep.fluid.operator == "mcgvt"

    def eta_op(case):          # an MVT operator with eta2 = 0.01, verified as if it declared 0
        from dataclasses import replace
        return ReferenceOperator("gp-asm", "mvt", probes_only=True)(replace(case, eta2=0.01))

    rep = verify_operator(eta_op, kernel="wendland-c2")
    assert rep.fluid.operator == "mvt" and rep.fluid.eta2 == pytest.approx(0.01, abs=1e-6)
    assert "not the declared eta2" in rep.fluid.describe()
    ok = verify_operator(eta_op, kernel="wendland-c2", eta2=0.01)
    assert ok.behaves_like.matched and ok.fluid.matched and ok.fluid.eta2 == 0.01


# ----------------------------------------------------------------------------- bad output, bad input
def _bad(value):
    def op(case):
        return value(case)
    return op


@pytest.mark.parametrize("make, match", [
    (lambda c: np.zeros(len(c.fluid) - 1), r"shape \(\d+,\)"),
    (lambda c: np.zeros((len(c.fluid), 1)), "shape"),
    (lambda c: list(np.zeros(len(c.fluid))), "returned list"),
    (lambda c: None, "returned NoneType"),
    (lambda c: np.full(len(c.fluid), np.nan), "nan at fluid particle 0"),
    (lambda c: np.where(c.fluid.y > 0.3, np.inf, 0.0), "inf at fluid particle"),
    (lambda c: np.zeros(len(c.fluid), complex), "dtype complex"),
    (lambda c: np.full(len(c.fluid), -1e300), "more than 1e[+]150 in magnitude"),
])
def test_bad_operator_output_is_named(make, match):
    with pytest.raises(OperatorError, match=match):
        verify_operator(_bad(make), kernel="wendland-c2", h=(0.1, 0.05))


def test_an_operator_that_raises_is_reported_with_its_traceback():
    def my_broken_loop(case):
        return case.fluid.u[10 ** 9]

    with pytest.raises(OperatorError) as info:
        verify_operator(my_broken_loop, kernel="wendland-c2", h=(0.1, 0.05))
    msg = str(info.value)
    assert "raised IndexError" in msg and "Traceback" in msg and "my_broken_loop" in msg
    assert isinstance(info.value.__cause__, IndexError)


@pytest.mark.parametrize("kw, name", [
    (dict(kernel="nope"), "kernel"), (dict(h=(0.1,)), "h"), (dict(h=(0.1, 0.1)), "h"), (dict(h=(0.1, -0.05)), "h"),
    (dict(fields=()), "fields"), (dict(fields=("linear", "linear")), "fields"), (dict(fields=("bogus",)), "fields"),
    (dict(dx_over_h=0.0), "dx_over_h"), (dict(dx_over_h=2.0), "dx_over_h"), (dict(Uw=math.nan), "Uw"),
    (dict(eta2=-1.0), "eta2"), (dict(rho0=-1.0), "rho0"), (dict(periodic=1), "periodic"),
    (dict(margin=0.2), "margin"), (dict(perturbation=1.3), "perturbation"), (dict(perturbation=-0.3), "perturbation"),
    (dict(seed=-2), "seed"), (dict(dx_over_h=(0.5, 0.5)), "dx_over_h"), (dict(dx_over_h=(0.5, 1.5)), "dx_over_h"),
    (dict(dx_over_h=()), "dx_over_h"), (dict(dx_over_h="0.5"), "dx_over_h")])
def test_bad_arguments_are_refused_by_name(kw, name):
    args = dict(kernel="wendland-c2") | kw
    with pytest.raises((InputError, TypeError), match=f"`{name}`"):
        verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), **args)


def test_operator_must_be_callable():
    with pytest.raises(TypeError, match="`operator`"):
        verify_operator("gp-asm", kernel="wendland-c2")


def test_report_gates_check_their_arguments():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2", h=(0.1, 0.05))
    with pytest.raises(InputError, match="`wall`"):
        rep.assert_behaves_like("dbc")          # not a built-in wall (adami is, since issue 13)
    with pytest.raises(InputError, match="`behaviour`"):
        rep.assert_verdict("linear", "explodes")
    assert set(REFERENCE_WALLS) >= {"truncated"} and MATCH_TOL == 1e-10


def test_continuous_comparison_of_the_nearest_model():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2")
    gaps = [rep.continuous_gap("sine", h) for h in LADDER]
    assert all(g is not None and g < 1e-2 for g in gaps)
    y, L, _ = rep.profile("sine", 0.05)
    assert rep.continuous("sine", 0.05).shape == y.shape
    none = verify_operator(ReferenceOperator("truncated", "mvt", probes_only=True), kernel="wendland-c2",
                           h=(0.1, 0.05))
    assert none.continuous_gap("sine", 0.1) is None


def test_edge_pairs_of_a_kernel_that_jumps_are_detected():
    """gaussian3 at dx/h = 0.5: offsets with i^2 + j^2 = 36 sit at r = 3h exactly."""
    plain = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="gaussian3",
                            h=(0.1, 0.05))
    assert plain.behaves_like.matched and plain.behaves_like.edge_pairs == "not counted"
    edges = verify_operator(ReferenceOperator("gp-asm", "mvt", edges=True, probes_only=True), kernel="gaussian3",
                            h=(0.1, 0.05))
    b = edges.behaves_like
    assert b.edge_pairs == "counted" and b.label == "gp-asm × mvt" and b.matched
    assert b.deviations["gp-asm × mvt"] > 1e-6          # without the edge pairs it would look wrong
    assert any("EDGE PAIRS" in n for n in edges.notes)
    wc2 = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2", h=(0.1, 0.05))
    assert wc2.behaves_like.edge_pairs is None            # continuous at its support: nothing to detect


def test_compare_lists_the_rows_where_two_models_differ():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2", h=(0.1, 0.05))
    cmp = rep.compare("takeda", "mvt")
    assert cmp.rows["linear"] == () and cmp.deviation["linear"] <= MATCH_TOL      # takeda ≡ gp-asm on linear
    assert len(cmp.rows["quadratic"]) > 0 and max(cmp.rows["quadratic"]) < 2.0      # within one support (2h)
    assert "differs at y/h" in str(cmp)
    assert rep.compare("gp-asm", "mvt").rows == {"linear": (), "quadratic": (), "sine": ()}


def test_slip_fields_and_fields_without_curvature():
    from sphverify.fields import Linear

    rep = verify_operator(ReferenceOperator("takeda", "mvt", probes_only=True), kernel="wendland-c2",
                          fields=(Linear(offset=0.1), "sine"), h=(0.1, 0.05))
    assert rep.behaves_like.matched and rep.behaves_like.wall == "takeda"
    assert any("slip test" in n for n in rep.notes)
    only = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2",
                           fields=("linear",), h=(0.1, 0.05))
    assert only.fluid.operator is None and "not identifiable" in only.fluid.describe()
    assert str(only).startswith("[OK]")          # nothing to identify is not a failure


@pytest.mark.parametrize("dx_over_h, margin", [(0.3, 2.0), (0.25, 3.0)])
def test_other_lattices(dx_over_h, margin):
    for wall, op in (("gp-asm", "mvt"), ("ffp", "mcgvt")):
        rep = verify_operator(ReferenceOperator(wall, op, probes_only=True), kernel="wendland-c2",
                              dx_over_h=dx_over_h, margin=margin, h=(0.1, 0.05))
        assert rep.behaves_like.matched and _label(wall, op) in rep.behaves_like.equivalent


def test_an_operator_that_returns_zeros_is_not_called_a_factor():
    rep = verify_operator(lambda case: np.zeros(len(case.fluid)), kernel="wendland-c2", h=(0.1, 0.05))
    assert not rep.fluid.matched and "returns (nearly) 0" in str(rep) and str(rep).startswith("[!!]")
    water = verify_operator(_sum_of((1e-6, "gp-asm", "mvt")), kernel="wendland-c2", h=(0.1, 0.05))
    assert water.fluid.matched and water.fluid.factor == pytest.approx(1e-6, rel=1e-9)
