"""Gate my SPH code's viscous term and walls with sphverify (run: python -m pytest examples/my_sph_code -s).

Each test hands my operator to sphverify; the report is printed (see it with -s).
"""
import numpy as np
import pytest

import my_sph
from sphverify import verify_operator

KW = dict(kernel="wendland-c2", dx_over_h=0.5, h=(0.1, 0.05, 0.025))


def asm(case):
    return my_sph.laplacian(case, "asm")


def morris(case):
    return my_sph.laplacian(case, "morris")


def morris_uncapped(case):
    return my_sph.laplacian(case, "morris", beta_max=np.inf)


def adami(case):
    return my_sph.laplacian(case, "adami")


@pytest.mark.sph_operator(behaves_like="gp-asm", operator="mvt", verdicts={"linear": ("converges", np.inf)}, **KW)
def test_asm_ghosts_gate():
    """The same gate as a marker: sphverify's pytest plugin verifies the operator the test returns."""
    return asm


@pytest.mark.parametrize("periodic", [False, True])
def test_asm_ghosts_behave_like_gp_asm(periodic):
    report = verify_operator(asm, periodic=periodic, **KW)
    print(report)
    report.assert_behaves_like("gp-asm", operator="mvt")
    report.assert_verdict("linear", "converges", order=float("inf"))      # exact on the linear field
    assert report.shear_defect("linear", 0.05) == 0.0


def test_morris_1997_behaves_like_morris_and_differs_from_takeda_where_capped():
    report = verify_operator(morris, **KW)
    print(report)
    report.assert_behaves_like("morris", operator="mvt")           # sphverify's built-in Morris 1997 wall
    # without the cap Morris's wall particles are Takeda's images (they sit at the mirror positions)
    verify_operator(morris_uncapped, **KW).assert_behaves_like("takeda", operator="mvt")
    # the cap beta <= 1.5 changes every row whose support holds a wall particle deeper than d_a / 2
    dev = report.behaves_like.deviations["takeda × mvt"]
    print(f"morris (capped): nearest {report.behaves_like.label}, deviation {report.behaves_like.deviation:.3g}; "
          f"deviation from takeda × mvt {dev:.3g}")
    assert dev > 0.1
    where = report.compare("takeda", "mvt")
    print(where)
    for field in ("linear", "quadratic", "sine"):
        assert where.rows[field] == pytest.approx((0.25, 0.75))     # the first two rows: d_B/d_a > 1/2 only there
    assert report.verdict("linear").behaviour == "diverges"           # the cap breaks Takeda's linear exactness


def test_adami_2012_behaves_like_adami():
    report = verify_operator(adami, **KW)
    print(report)
    report.assert_behaves_like("adami", operator="mvt")             # sphverify's built-in Adami et al. 2012 wall
    assert report.fluid.matched and report.fluid.operator == "mvt" and not report.fluid.has_factor
    for field in ("linear", "quadratic", "sine"):
        assert report.verdict(field).behaviour in ("converges", "stagnates", "diverges")
    d = [report.shear_defect("linear", h) for h in KW["h"]]
    print(f"adami shear defect: {d}")
    assert np.ptp(d) < 1e-12 and abs(d[0]) < 0.5                        # self-similar, better than gp-u0m's 1/2


@pytest.mark.sph_operator(behaves_like="adami", operator="mvt", **KW)
def test_adami_gate():
    """The Adami gate as a marker."""
    return adami


@pytest.mark.sph_operator(behaves_like="gp-asm", operator="mvt", perturbation=0.3, **KW)
def test_asm_ghosts_gate_on_disordered_particles():
    """The same gate with every fluid particle displaced by up to 0.3 dx/2 (sphverify's perturbed strips)."""
    return asm


@pytest.mark.parametrize("periodic", [False, True])
def test_my_walls_on_disordered_particles(periodic):
    # ASM ghosts mirror the fluid wherever it is: still sphverify's gp-asm on the same scattered particles
    report = verify_operator(asm, perturbation=0.3, periodic=periodic, **KW)
    print(report)
    report.assert_behaves_like("gp-asm", operator="mvt")
    # Morris's wall particles stay on their lattice rows while the fluid moves: no longer Takeda's images
    uncapped = verify_operator(morris_uncapped, perturbation=0.3, periodic=periodic, **KW)
    print(uncapped.behaves_like.describe())
    assert uncapped.fluid.matched and not uncapped.behaves_like.matched
    assert uncapped.behaves_like.deviations["takeda × mvt"] > 1e-3
    adami_report = verify_operator(adami, perturbation=0.3, periodic=periodic, **KW)
    d = [adami_report.shear_defect("linear", h) for h in KW["h"]]
    print(f"adami on disordered particles: nearest {adami_report.behaves_like.label}; shear defect {d}")
    assert adami_report.fluid.matched and all(np.isfinite(d))
    adami_report.assert_behaves_like("adami", operator="mvt")   # the built-in Adami on the same scattered particles
