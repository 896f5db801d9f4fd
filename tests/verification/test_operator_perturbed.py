"""verify_operator on perturbed strips (perturbation = ε > 0) and on ladders of dx/h.

Independent references: the lattice and its displacements are rebuilt here from the protocol's
words (x = i dx, y = (j + 1/2) dx, then ``default_rng(seed).uniform(-ε/2, ε/2, (n, 2))`` in
units of dx: at ε <= 1 no draw can reach y <= 0, so none is redrawn); the scattered-particle
operator of ``sphverify.solver.scattered`` (its own cell lists, pair list and source builder) is
pointed at the strips through the protocol, and must be recognised as itself.
"""
import math

import numpy as np
import pytest

import _readme

from sphverify.errors import InputError
from sphverify.scenes._lattice import perturb
from sphverify.solver.scattered import ScatteredChannel
from sphverify.verification.operator_case import operator_case
from sphverify.verification.operator_check import (MATCH_TOL, MODELS, REFERENCE_WALLS, ReferenceOperator,
                                                   verify_operator)

EPS = 0.3
KW = dict(kernel="wendland-c2", h=(0.1, 0.05, 0.025))


def _lattice(case):
    """(i, j) of every fluid particle of the unperturbed case."""
    return case.fluid.x / case.dx, case.fluid.y / case.dx - 0.5


# ----------------------------------------------------------------------------- the arrangement
@pytest.mark.parametrize("periodic", [False, True])
@pytest.mark.parametrize("seed", [0, 7])
def test_perturbed_strip_is_the_seeded_uniform_draw_on_the_lattice(periodic, seed):
    h = 0.05
    base = operator_case("sine", kernel="wendland-c2", h=h, periodic=periodic)
    case = operator_case("sine", kernel="wendland-c2", h=h, periodic=periodic, perturbation=EPS, seed=seed)
    dx = case.dx
    i, j = _lattice(base)
    d = np.random.default_rng(seed).uniform(-EPS / 2, EPS / 2, size=(i.size, 2))
    x, y = (i + d[:, 0]) * dx, (j + 0.5 + d[:, 1]) * dx
    if periodic:
        P = case.period
        x = x - P * np.floor((x + 0.5 * P) / P)
        assert np.all((case.fluid.x >= -P / 2) & (case.fluid.x < P / 2))
    np.testing.assert_allclose(case.fluid.x, x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(case.fluid.y, y, rtol=0, atol=1e-15)
    assert np.all(case.fluid.y > 0.0)
    assert np.max(np.abs(case.fluid.y - base.fluid.y)) <= EPS * dx / 2
    # the wall particles stay on the lattice; velocities follow the displaced heights; volumes stay dx^2
    for c in ("x", "y", "u", "volume", "mass", "rho"):
        np.testing.assert_array_equal(getattr(case.wall, c), getattr(base.wall, c))
    np.testing.assert_allclose(case.fluid.u, np.sin(np.pi * case.fluid.y), rtol=0, atol=1e-15)   # Uw = 0
    np.testing.assert_array_equal(case.fluid.volume, np.full(i.size, dx * dx))
    # probes: the particles of the lattice column i = 0, sorted by their displaced y
    col = np.flatnonzero((np.rint(i) == 0) & np.isin(np.arange(i.size), base.probe))
    assert sorted(case.probe.tolist()) == sorted(col.tolist())
    assert np.all(np.diff(case.fluid.y[case.probe]) > 0)
    assert np.max(np.abs(case.fluid.x[case.probe])) <= EPS * dx / 2
    assert (case.perturbation, case.seed) == (EPS, seed)


def test_one_arrangement_in_units_of_dx_for_every_h_and_field():
    a = operator_case("linear", kernel="wendland-c2", h=0.1, perturbation=EPS, seed=3)
    b = operator_case("sine", kernel="wendland-c2", h=0.025, perturbation=EPS, seed=3)
    c = operator_case("linear", kernel="wendland-c2", h=0.1, perturbation=EPS, seed=4)
    np.testing.assert_allclose(a.fluid.x / a.dx, b.fluid.x / b.dx, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a.fluid.y / a.dx, b.fluid.y / b.dx, rtol=0, atol=1e-12)
    assert np.max(np.abs(a.fluid.y - c.fluid.y)) > 0.01 * a.dx          # another seed, another arrangement


def test_displacements_that_cross_the_wall_are_redrawn_not_clipped():
    rng = np.random.default_rng(1)
    y0 = np.full(20000, 0.1)
    x, y = perturb(np.zeros(y0.size), y0, 1.0, 1.0, rng, lambda idx, yn: yn > 0.0)
    assert np.all(y > 0.0) and np.all(np.abs(y - 0.1) <= 0.5) and np.all(np.abs(x) <= 0.5)
    # redrawn, so y is uniform on (0, 0.6]: no pile-up at the wall as clipping would give
    assert np.mean(y < 0.01) < 0.05
    assert abs(np.mean(y) - 0.3) < 0.01


# ----------------------------------------------------------------------------- sphverify's scattered operator
class Scattered:
    """A protocol operator on ``solver.scattered.ScatteredChannel`` (lattice volumes dx^2).

    The strip is embedded in the x-periodic channel of that module: period = the strip's (periodic)
    or wide enough that no pair wraps (open); width B above every fluid particle (its top wall
    never reaches the probes); the case's wall particles as the FFP particles.
    """

    def __init__(self, wall, operator):
        self.wall, self.operator = wall, operator
        self.__qualname__ = f"Scattered({wall}, {operator})"

    def __call__(self, case):
        f, dx = case.fluid, case.dx
        R = math.ceil(case.radius / dx)
        if case.period is not None:
            L = case.period
        else:
            L = 2 * (math.ceil(np.max(np.abs(f.x)) / dx) + R + 2) * dx
        B = (math.ceil(np.max(f.y) / dx) + 1) * dx
        ffp = (case.wall.x, case.wall.y) if self.wall == "ffp" else None
        sc = ScatteredChannel(self.wall, self.operator, case.kernel, case.h, dx / case.h, f.x, f.y, L=L, B=B,
                              volumes="lattice", ffp=ffp, eta2=case.eta2)
        return sc.laplacian(f.u, uw_bottom=case.Uw, uw_top=0.0)


# the walls ScatteredChannel has (adami, morris and marrone have no channel lattice sum yet)
WALLS4 = [w for w in REFERENCE_WALLS if w in ("gp-asm", "gp-u0m", "ffp", "takeda")]


@pytest.mark.parametrize("periodic", [False, True])
@pytest.mark.parametrize("operator", ["mvt", "mcgvt"])
@pytest.mark.parametrize("wall", WALLS4)
@pytest.mark.parametrize("kernel", ["wendland-c2", "gaussian3"])
def test_scattered_operators_are_recognised_as_themselves_on_perturbed_strips(kernel, wall, operator, periodic):
    rep = verify_operator(Scattered(wall, operator), kernel=kernel, perturbation=EPS, periodic=periodic, Uw=0.25,
                          h=(0.1, 0.05))
    b, label = rep.behaves_like, f"{wall} × {operator}"
    assert b.matched and label in b.equivalent and b.deviation <= MATCH_TOL, str(rep)
    for other, dev in b.deviations.items():
        if other not in b.equivalent:
            assert dev > MATCH_TOL, (other, dev)
    assert rep.fluid.matched and rep.fluid.operator == operator and not rep.fluid.has_factor
    assert b.edge_pairs is None               # no pair sits at r = radius on scattered particles


@pytest.mark.parametrize("wall", WALLS4)
def test_reference_equals_the_scattered_channel_at_the_probes(wall):
    """Consistency check: two sphverify paths (they share the pair weight and the mirror rule)."""
    for op in ("mvt", "mcgvt"):
        case = operator_case("sine", kernel="wendland-c2", h=0.05, perturbation=0.5, seed=2, Uw=0.5, eta2=0.01)
        a = ReferenceOperator(wall, op)(case)[case.probe]
        b = Scattered(wall, op)(case)[case.probe]
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.max(np.abs(b)))


def test_lattice_equivalences_are_computed_not_assumed():
    lat = verify_operator(ReferenceOperator("gp-u0m", "mvt", probes_only=True), **KW)
    per = verify_operator(ReferenceOperator("gp-u0m", "mvt", probes_only=True), perturbation=EPS, **KW)
    assert "ffp × mvt" in lat.behaves_like.equivalent          # FFP ≡ GP-U0M on the unsheared lattice
    assert per.behaves_like.equivalent == ("gp-u0m × mvt",)    # the wall particles no longer mirror the fluid
    assert per.behaves_like.deviations["ffp × mvt"] > 1e-3
    # Takeda's images see u_a's slope: on a linear field they carry ASM's values whatever the arrangement
    asm = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), perturbation=EPS, **KW)
    assert "takeda × mvt" in asm.behaves_like.equivalent_on["linear"]
    assert "takeda × mvt" not in asm.behaves_like.equivalent


def test_profile_on_a_perturbed_strip_reads_the_probe_particles():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), perturbation=EPS, seed=5, **KW)
    case = operator_case("sine", kernel="wendland-c2", h=0.05, perturbation=EPS, seed=5)
    y, L, exact = rep.profile("sine", 0.05)
    x, y2 = rep.probe_positions("sine", 0.05)
    np.testing.assert_array_equal(y, case.fluid.y[case.probe])
    np.testing.assert_array_equal(y2, y)
    np.testing.assert_array_equal(x, case.fluid.x[case.probe])
    np.testing.assert_allclose(exact, -np.pi**2 * np.sin(np.pi * y), rtol=1e-14, atol=1e-14)      # f = sin(pi y)
    assert np.max(np.abs(x)) <= EPS * case.dx / 2 and 0 < np.min(np.abs(x))
    assert rep.perturbation == EPS and rep.seed == 5
    assert any("perturbed strips" in n for n in rep.notes) and "perturbed (ε = 0.3, seed 5)" in str(rep)
    # the disordered sum is not exact on the linear field even with ASM ghosts: at fixed dx/h its error grows like 1/h
    v = rep.verdict("linear")
    assert v.behaviour == "diverges" and v.order == pytest.approx(1.0, abs=1e-9)


# ----------------------------------------------------------------------------- ladders of dx/h
def test_dx_ladder_converges_to_the_continuous_laplacian_at_fixed_h():
    rep = verify_operator(ReferenceOperator("gp-u0m", "mvt", probes_only=True), kernel="wendland-c2",
                          dx_over_h=(0.5, 0.25, 0.125), h=(0.1, 0.05), fields=("linear", "quadratic"))
    assert rep.dx_over_h == 0.5 and rep.dx_ladder == (0.5, 0.25, 0.125)
    assert rep.behaves_like.matched and rep.behaves_like.wall == "gp-u0m"
    for field, p in (("linear", 1.5), ("quadratic", 3.0)):
        cc = rep.continuous_convergence(field)
        assert cc.h == 0.05 and cc.dx_over_h == (0.5, 0.25, 0.125) and cc.model == "gp-u0m × mvt"
        assert cc.gaps[0] > cc.gaps[1] > cc.gaps[2]
        assert cc.verdict.behaviour == "converges" and cc.verdict.order > p, cc.describe()
        assert cc.gaps == tuple(rep.continuous_gap(field, 0.05, r) for r in rep.dx_ladder)
    readme = _readme.sentence("**A ladder of dx/h**")
    lin = _readme.after("order ", readme.split("GP-U0M ×", 1)[1])[0]
    quad = _readme.after("linear field, ", readme)[0]
    _readme.assert_as_printed(rep.continuous_convergence("linear").verdict.order, lin, "linear order")
    _readme.assert_as_printed(rep.continuous_convergence("quadratic").verdict.order, quad, "quadratic order")
    text = str(rep)
    assert "convergence to the continuous Laplacian of gp-u0m × mvt at fixed h" in text
    assert "dx/h = 0.25:" in text and "dx/h = 0.5 (primary):" in text
    assert any("self-similar" in n and "dx/h ladder" in n for n in rep.notes)
    d = rep.to_dict()
    assert d["dx_over_h_ladder"] == [0.5, 0.25, 0.125]
    assert len(d["fields"]["linear"]["by_dx_over_h"]) == 3
    assert d["fields"]["linear"]["continuous_convergence"]["gaps"] == list(rep.continuous_convergence("linear").gaps)
    rep.to_markdown()
    rep._repr_html_()


def test_dx_ladder_profiles_verdicts_and_shear_defects_per_dx():
    rep = verify_operator(ReferenceOperator("gp-u0m", "mvt", probes_only=True), kernel="wendland-c2",
                          dx_over_h=(0.5, 0.25), h=(0.1, 0.05), fields=("linear",))
    for r in (0.5, 0.25):
        y, L, exact = rep.profile("linear", 0.05, r)
        dx = r * 0.05
        np.testing.assert_allclose(y, (np.arange(y.size) + 0.5) * dx, rtol=1e-14)
        assert y[-1] >= 3 * 2 * 0.05                           # up to 3 radii (wendland-c2: radius 2h)
        np.testing.assert_array_equal(exact, 0.0)
        # self-similar at fixed dx/h: the linear field's first-row value scales exactly like 1/h
        e = rep.first_row_errors("linear", r)
        assert e[1] == pytest.approx(2 * e[0], rel=1e-12)
        assert rep.verdict("linear", r).behaviour == "diverges"
        # U0M's shear defect tends to 1/2 as dx/h -> 0 (README: the L1 norm -> 1/2)
        assert 0.49 < rep.shear_defect("linear", 0.05, r) < 0.5
    y0, _, _ = rep.profile("linear", 0.05)
    np.testing.assert_array_equal(y0, rep.profile("linear", 0.05, 0.5)[0])   # None: the primary dx/h
    assert rep.shear_defect("linear", 0.05, 0.25) > rep.shear_defect("linear", 0.05)
    with pytest.raises(InputError, match="`dx_over_h`"):
        rep.profile("linear", 0.05, 0.125)
    with pytest.raises(InputError, match="`dx_over_h`"):
        rep.verdict("linear", dx_over_h=0.3)


def test_one_dx_over_h_has_no_convergence_table():
    rep = verify_operator(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2",
                          h=(0.1, 0.05), fields=("quadratic",))
    assert rep.dx_ladder == (0.5,)
    cc = rep.continuous_convergence("quadratic")
    assert cc.verdict is None and len(cc.gaps) == 1
    assert "convergence to the continuous" not in str(rep)


def test_a_user_operator_sees_every_dx_over_h_of_the_ladder():
    seen = []

    def op(case):
        seen.append(round(case.dx / case.h, 12))
        return ReferenceOperator("gp-asm", "mvt", probes_only=True)(case)

    verify_operator(op, kernel="wendland-c2", dx_over_h=(0.5, 0.25), h=(0.1, 0.05), fields=("linear", "sine"))
    assert sorted(seen) == [0.25] * 4 + [0.5] * 4


def test_perturbed_cases_round_trip_through_files(tmp_path):
    from sphverify.verification.operator_files import export_cases

    ex = export_cases(tmp_path, kernel="wendland-c2", h=(0.1, 0.05), fields=("linear", "sine"), perturbation=EPS,
                      seed=2)
    assert ex.manifest["options"]["perturbation"] == EPS and ex.manifest["options"]["seed"] == 2
    for entry in ex.manifest["cases"]:
        case = operator_case(entry["field"], kernel="wendland-c2", h=entry["h"], perturbation=EPS, seed=2)
        with np.load(tmp_path / entry["npz"]) as z:
            np.testing.assert_array_equal(z["fluid_y"], case.fluid.y)
        np.savetxt(tmp_path / f"{entry['name']}.txt", Scattered("gp-asm", "mvt")(case), fmt="%.17g")
    rep = verify_operator(results=tmp_path)
    assert rep.perturbation == EPS and rep.seed == 2
    assert rep.behaves_like.matched and rep.behaves_like.label == "gp-asm × mvt"
    with pytest.raises(InputError, match="`seed`"):
        verify_operator(results=tmp_path, seed=3)          # not the manifest's: refused
