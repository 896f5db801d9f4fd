"""verify_operator and the Adami, Morris and Marrone references on the protocol's lattice.

Independent checks of these references are the brute-force sums of test_operator_reference.py;
here: what the models are on the lattice (equivalences, verdicts, shear defects) and the
lattice sums converging to the continuous Laplacian (a quadrature sharing with them only the
wall models' formulas) as dx/h -> 0 at fixed h.
"""
import numpy as np
import pytest

import sphverify
from sphverify.walls import Morris
from sphverify.verification.operator_case import operator_case
from sphverify.verification.operator_check import ReferenceOperator, _reference, _Sources, verify_operator

KW = dict(kernel="wendland-c2", h=(0.1, 0.05, 0.025))


def _label(w, o):
    return f"{w} × {o}"


@pytest.mark.parametrize("kernel", ["wendland-c2", "gaussian"])
@pytest.mark.parametrize("field", ["quadratic", "sine"])
def test_uncapped_morris_is_takeda_on_the_unsheared_lattice(kernel, field):
    """Fixed wall particles at the mirror positions, beta unbounded: Takeda's images (to rounding)."""
    case = operator_case(field, kernel=kernel, h=0.05, Uw=0.3)
    src = _Sources(case)
    a = _reference(case, src, Morris(np.inf), "mvt", case.probe)
    b = _reference(case, src, "takeda", "mvt", case.probe)
    assert np.max(np.abs(a - b)) <= 1e-12 * (np.pi / case.h + np.pi**2)
    capped = _reference(case, src, "morris", "mvt", case.probe)
    assert np.max(np.abs(capped - b)) > 1e-3 * np.max(np.abs(b))     # the cap matters


def test_marrone_equals_gp_asm_on_linear_fields_only():
    """The linear MLS value reproduces a linear field on any particle set: ghosts of GP-ASM."""
    rep = verify_operator(ReferenceOperator("marrone", "mvt", probes_only=True), **KW)
    b = rep.behaves_like
    assert b.matched and b.label == _label("marrone", "mvt") and b.equivalent == (_label("marrone", "mvt"),)
    assert _label("gp-asm", "mvt") in b.equivalent_on["linear"]
    assert _label("gp-asm", "mvt") not in b.equivalent_on["quadratic"]
    rep.assert_verdict("linear", "converges", order=float("inf"))
    assert rep.shear_defect("linear", 0.05) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("wall", ["adami", "morris"])
def test_verdicts_and_shear_defects(wall):
    rep = verify_operator(ReferenceOperator(wall, "mvt", probes_only=True), **KW)
    d = [rep.shear_defect("linear", h) for h in KW["h"]]
    assert np.ptp(d) <= 1e-12            # self-similar lattice: one number per model
    # neither transmits the whole wall shear stress, both more than gp-u0m (defect 1/2)
    assert 0.0 < d[0] < 0.5
    assert rep.verdict("linear").behaviour == "diverges"
    assert rep.verdict("quadratic").behaviour == "stagnates"


@pytest.mark.parametrize("wall", ["adami", "marrone", "morris"])
@pytest.mark.parametrize("operator", ["mvt", "mcgvt"])
def test_lattice_sums_converge_to_the_continuous_laplacian(wall, operator):
    h, gaps = 0.1, []
    for r in (0.5, 0.25, 0.125):
        case = operator_case("quadratic", kernel="wendland-c4", h=h, dx_over_h=r)
        rows = case.probe[case.fluid.y[case.probe] < 2.5 * h]
        L = ReferenceOperator(wall, operator)(case)[rows]
        cont = sphverify.laplacian("quadratic", wall, operator, "wendland-c4", h, case.fluid.y[rows])
        gaps.append(float(np.max(np.abs(L - cont))))
    print(wall, operator, gaps)
    assert gaps[2] < gaps[1] < gaps[0] and gaps[2] < 0.3 * gaps[0], gaps
