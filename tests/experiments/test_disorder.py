"""Disordered particles and few neighbours: the scattered-particle Laplacian and the two studies.

Independent values: ``discrete_laplacian`` (the lattice solver's halved pair loop)
on the lattice; the matrix against the direct sum; the domain area L B; the raw
random draw of ``default_rng``; a long explicit run of ``sphverify.simulate``
(time stepping, not a linear solve) for the Poiseuille steady state; and the
closed-form mirror identities (Takeda = ASM on a linear no-slip field).
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

import sphverify
from sphverify.errors import InputError
from sphverify.solver.discrete import discrete_laplacian
from sphverify.solver.lattice import Lattice
from sphverify.solver.scattered import ScatteredChannel, scattered_laplacian
from sphverify.experiments.disorder import (DisorderStudy, FewNeighboursStudy, disorder_study, few_neighbours_study,
                                            field_errors, perturbed_lattice, poiseuille_steady, relaxed_arrangement)

WALLS = ("gp-asm", "gp-u0m", "ffp", "takeda")
OPERATORS = ("mvt", "mcgvt")
H = 0.1          # quick level
U0 = math.sqrt(80.0) / 8.0


def _lattice(h=H, dx_over_h=0.5, kernel="gaussian3"):
    return Lattice(h=h, dx=dx_over_h * h, support=sphverify.KERNELS.resolve(kernel).support)


def _errors(wall, op, eps, seed, field, h=H, kernel="gaussian3", volumes="kernel-sum"):
    lat = _lattice(h, kernel=kernel)
    x, y, _ = perturbed_lattice(lat, eps, seed)
    return field_errors(ScatteredChannel(wall, op, kernel, h, 0.5, x, y, volumes=volumes), field)


# ----------------------------------------------------------------- the operator on the lattice
@pytest.mark.parametrize("kernel", ["gaussian3", "wendland-c2"])
@pytest.mark.parametrize("wall", WALLS)
def test_scattered_laplacian_on_the_lattice_equals_discrete_laplacian(wall, kernel):
    lat = _lattice(kernel=kernel)
    x, y, _ = lat.fluid()
    for op in OPERATORS:
        for field in ("linear", "quadratic"):
            _, ref = discrete_laplacian(field, wall, op, kernel, H, 0.5)
            got = scattered_laplacian(field, wall, op, kernel, H, 0.5, x, y, volumes="lattice")
            assert np.max(np.abs(got - ref.ravel())) < 1e-12, (wall, op, field)


@pytest.mark.parametrize("wall", WALLS)
def test_matrix_reproduces_the_direct_sum_on_disordered_particles(wall):
    lat = _lattice()
    x, y, ffp = perturbed_lattice(lat, 0.5, 3, ffp_disorder=True, ffp=lat.ffp_rows())
    rng = np.random.default_rng(11)
    for op in OPERATORS:
        sc = ScatteredChannel(wall, op, "gaussian3", H, 0.5, x, y, ffp=ffp if wall == "ffp" else None)
        u = rng.normal(size=sc.n)
        A, r = sc.matrix(0.3, -0.7)
        direct = sc.laplacian(u, 0.3, -0.7)
        assert np.max(np.abs(A @ u + r - direct)) < 1e-9 * np.max(np.abs(direct))


def test_takeda_equals_asm_on_a_linear_no_slip_field_under_disorder():
    # for f = y, Uw = 0: ASM ghost 2 Uw - f(d_b) = -d_b; Takeda Uw - (d_b/y_a)(y_a - Uw) = -d_b
    lat = _lattice()
    x, y, _ = perturbed_lattice(lat, 0.5, 5)
    a = scattered_laplacian("linear", "gp-asm", "mvt", "gaussian3", H, 0.5, x, y)
    t = scattered_laplacian("linear", "takeda", "mvt", "gaussian3", H, 0.5, x, y)
    near = y < 0.5
    assert np.max(np.abs(a[near] - t[near])) < 1e-10 * np.max(np.abs(a))


# ----------------------------------------------------------------- arrangements and volumes
def test_displacements_crossing_a_wall_are_redrawn_not_clipped():
    lat = _lattice(h=0.05)
    eps, seed = 1.9, 7                 # displacements up to 0.95 dx: the first rows can cross
    x0, y0, _ = lat.fluid()
    x, y, _ = perturbed_lattice(lat, eps, seed)
    a = 0.5 * eps * lat.dx
    raw = np.random.default_rng(seed).uniform(-a, a, size=(x0.size, 2))
    kept = (y0 + raw[:, 1] > 0) & (y0 + raw[:, 1] < lat.B)
    assert (~kept).sum() > 20                                    # the case does occur (38 of 160 here)
    assert np.all((y > 0) & (y < lat.B))
    dx = (x - x0 + 0.5 * lat.L) % lat.L - 0.5 * lat.L
    np.testing.assert_array_equal(y[kept], y0[kept] + raw[kept, 1])     # untouched draws stay
    assert np.allclose(dx[kept], raw[kept, 0], atol=1e-12)
    # a redrawn first-row particle's displacement towards its wall is uniform on (-dx/2, a]:
    # no atom at the wall (clipping would put one there), and its x draw is fresh and uniform
    bottom = np.isclose(y0, 0.5 * lat.dx)
    toward = np.where(bottom, y - y0, y0 - y)[~kept]
    assert np.min(np.minimum(y, lat.B - y)[~kept]) > 1e-3 * lat.dx
    assert stats.kstest(toward, stats.uniform(loc=-0.5 * lat.dx, scale=0.5 * lat.dx + a).cdf).pvalue > 1e-3
    assert stats.kstest(dx[~kept], stats.uniform(loc=-a, scale=2 * a).cdf).pvalue > 1e-3
    assert not np.allclose(dx[~kept], raw[~kept, 0])


def test_disordered_ffp_particles_stay_beyond_their_walls():
    lat = _lattice()
    fx, fy, kind = lat.ffp_rows()
    _, _, (px, py) = perturbed_lattice(lat, 1.6, 2, ffp_disorder=True, ffp=(fx, fy, kind))
    assert np.all(np.where(kind == 1, py < 0, py > lat.B))
    assert not np.allclose(py, fy)


@pytest.mark.parametrize("wall", WALLS)
def test_kernel_sum_volumes_sum_to_the_channel_area(wall):
    lat = _lattice()
    area = lat.L * lat.B
    x, y, _ = lat.fluid()
    sc = ScatteredChannel(wall, "mvt", "gaussian3", H, 0.5, x, y)
    assert abs(sc.volumes.sum() / area - 1) < 1e-5           # lattice: the gaussian3 lattice sum, 1 - 4.8e-6
    for seed in range(2):
        x, y, _ = perturbed_lattice(lat, 0.5, seed)
        sc = ScatteredChannel(wall, "mvt", "gaussian3", H, 0.5, x, y)
        assert abs(sc.volumes.sum() / area - 1) < 3e-3        # disorder: 1/sum W is biased at O(eps^2)


def test_relaxed_arrangement_is_more_uniform_than_random():
    lat = _lattice()
    x, y = relaxed_arrangement(lat, "gaussian3", 0, iterations=40)
    assert x.size == lat.n and np.all((y > 0) & (y < lat.B))
    sc = ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, x, y)
    bulk = np.minimum(y, 1 - y) >= lat.reach
    rng = np.random.default_rng(0)
    xr, yr = rng.uniform(-1, 1, lat.n), rng.uniform(0, 1, lat.n)
    sr = ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, xr, yr)
    bulk_r = np.minimum(yr, 1 - yr) >= lat.reach
    # std of dx^2 sum W: ~0.1 for Poisson points at 108 neighbours; relaxation brings it well below
    assert np.std(sc.kernel_sum[bulk]) < 0.1 * np.std(sr.kernel_sum[bulk_r])


def test_reference_error_is_the_bulk_error_of_the_centred_quadratic():
    # ref_a = L[(y - y_a)^2 / 2]_a - 1, here evaluated directly, one particle at a time
    lat = _lattice()
    x, y, _ = perturbed_lattice(lat, 0.4, 1)
    sc = ScatteredChannel("gp-asm", "mcgvt", "gaussian3", H, 0.5, x, y)
    got = field_errors(sc, "quadratic")
    bulk = np.flatnonzero(np.minimum(y, 1 - y) >= lat.reach)
    direct = np.array([sc.laplacian(0.5 * (y - y[a]) ** 2, 0.5 * y[a] ** 2, 0.5 * (1 - y[a]) ** 2)[a] - 1.0
                       for a in bulk])
    assert np.sqrt(np.mean(direct**2)) == pytest.approx(got.error_ref_l2, rel=1e-9)
    assert np.max(np.abs(direct)) == pytest.approx(got.error_ref_linf, rel=1e-9)
    assert got.error_ref_l2 < 0.5 * got.error_bulk_l2          # the slope term E_1 y_a is gone
    lin = field_errors(sc, "linear")
    assert lin.error_ref_l2 == pytest.approx(lin.error_bulk_l2, rel=1e-12)


# ----------------------------------------------------------------- statistical claims
@pytest.mark.parametrize("wall,field", [("gp-u0m", "quadratic"), ("gp-asm", "quadratic"), ("ffp", "linear"),
                                        ("takeda", "quadratic")])
def test_error_tends_to_the_lattice_value_linearly_in_eps(wall, field):
    # wendland-c2: w' -> 0 at the support edge, so pairs crossing it change nothing at first order
    e0 = _errors(wall, "mvt", 0.0, 0, field, kernel="wendland-c2").error_wall_l2
    d3 = abs(_errors(wall, "mvt", 1e-3, 0, field, kernel="wendland-c2").error_wall_l2 - e0)
    d4 = abs(_errors(wall, "mvt", 1e-4, 0, field, kernel="wendland-c2").error_wall_l2 - e0)
    assert d3 < 1e-2 * e0
    assert 5 < d3 / d4 < 20                                       # O(eps)


def test_gaussian3_error_jumps_at_eps_zero_plus_by_the_edge_pairs():
    # gaussian3's derivative jumps at q = 3 (w' = -6 e^-9 there): the lattice pairs exactly at the
    # support edge (excluded) move in or out under any displacement, a jump that does not shrink with eps
    e0 = _errors("gp-u0m", "mvt", 0.0, 0, "quadratic").error_wall_l2
    d = [abs(_errors("gp-u0m", "mvt", eps, 0, "quadratic").error_wall_l2 - e0) for eps in (1e-4, 1e-5)]
    assert d[1] > 0.5 * d[0] and d[0] < 1e-3 * e0


def test_asm_linear_wall_error_grows_with_eps_from_rounding():
    means = [np.mean([_errors("gp-asm", "mvt", e, s, "linear").error_wall_linf for s in range(3)])
             for e in (0.0, 0.1, 0.3, 0.5)]
    assert means[0] < 1e-13
    assert means[1] > 1e-2 and means[1] < means[2] < means[3]
    # and it is the bulk's disorder error, not a wall error: same order as the bulk rms
    bulk = np.mean([_errors("gp-asm", "mvt", 0.3, s, "linear").error_bulk_linf for s in range(3)])
    assert 0.3 < means[2] / bulk < 3


def test_u0m_linear_wall_singularity_survives_disorder():
    # h L(0) -> 1.129 (gaussian3, MVT, continuous); the first layer sits at y = dx/2 on the lattice
    hl = {}
    for h in (0.1, 0.05):
        e = [_errors("gp-u0m", "mvt", 0.3, s, "linear", h=h) for s in range(2)]
        hl[h] = h * np.mean([x.error_wall_l2 for x in e])
        assert np.mean([x.error_wall_l2 for x in e]) > 5 * np.mean([x.error_bulk_l2 for x in e])
    assert hl[0.05] / hl[0.1] == pytest.approx(1.0, abs=0.1)        # ~1/h
    assert 0.3 < hl[0.1] < 1.2


# ----------------------------------------------------------------- Poiseuille
@pytest.mark.parametrize("wall", WALLS)
def test_sparse_steady_state_equals_a_long_explicit_run(wall):
    # untruncated Gaussian: the explicit run shears the lattice (rows move at their own u), and
    # only the Gaussian's row sums are shift-invariant to rounding; t_end = 30 is nu t / B^2 = 3.4
    lat = Lattice(h=H, dx=0.05, support=math.inf)
    x, y, row = lat.fluid()
    sc = ScatteredChannel(wall, "mvt", "gaussian", H, 0.5, x, y, volumes="lattice")
    u, m = poiseuille_steady(sc)
    r = sphverify.simulate("poiseuille", wall, "mvt", kernel="gaussian", h=H, t_end=30.0, dt_factor=0.25)
    rows = np.bincount(row, weights=u) / lat.nx
    assert np.max(np.abs(r.u - rows)) < 1e-9 * U0
    assert m.ek_deviation == pytest.approx(r.deviation[-1], abs=1e-8)


def test_sparse_steady_state_with_gaussian3_within_the_sheared_lattice_effect():
    # with gaussian3 the sheared lattice of the explicit run differs from the frozen one by ~1.5e-4 U0
    lat = _lattice()
    x, y, row = lat.fluid()
    sc = ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, x, y, volumes="lattice")
    u, _ = poiseuille_steady(sc)
    r = sphverify.simulate("poiseuille", "gp-asm", "mvt", kernel="gaussian3", h=H, t_end=30.0, dt_factor=0.25)
    assert np.max(np.abs(r.u - np.bincount(row, weights=u) / lat.nx)) < 1e-3 * U0


def test_disorder_study_quick_keeps_the_paper_poiseuille_ranking():
    d = disorder_study(walls=("gp-asm", "gp-u0m"), operators=("mvt",), level="quick", seeds=range(2),
                       eps=(0.0, 0.5), relaxed=False)
    json.dumps(d.as_dict())
    dev = {(p.wall, p.eps): abs(p.ek_deviation_mean) for p in d.poiseuille}
    for eps in (0.0, 0.5):
        assert dev["gp-u0m", eps] > 5 * dev["gp-asm", eps]
    row = next(r for r in d.rows if r.wall == "gp-asm" and r.field == "linear" and r.eps == 0.0)
    assert row.error_wall_linf_mean < 1e-12 and row.n_seeds == 1
    assert {"error_wall_linf_std", "error_bulk_l2_mean", "ratio_wall_bulk_l2", "neighbours_mean"} <= set(row.as_dict())


def test_few_neighbours_counts():
    d = few_neighbours_study(walls=("gp-asm",), operators=("mvt",), fields=("linear",),
                             kernels=("gaussian3", "wendland-c2"), dx_over_h=(1.0,), eps=(0.0,), level="quick",
                             poiseuille=False)
    nb = {r.kernel: r.neighbours_mean for r in d.rows}
    i, j = np.meshgrid(np.arange(-4, 5), np.arange(-4, 5))
    inside = {q: int(np.sum(i * i + j * j < q * q)) - 1 for q in (2, 3)}   # open support, self excluded
    assert inside == {2: 8, 3: 24}
    assert nb == {"gaussian3": inside[3], "wendland-c2": inside[2]}
    assert d.crossover[0].exact


# ----------------------------------------------------------------- bad input
@pytest.mark.parametrize("call,match", [
    (lambda: perturbed_lattice(_lattice(), -0.1, 0), "`eps`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, [0.0], [0.0]), "`y`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, [0.0, 1.0], [0.5]), "`x` and `y`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, [0.0], [0.5], volumes="shepard"), "`volumes`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, [0.0], [0.5], ffp=([0.0], [-0.1])), "`ffp`"),
    (lambda: ScatteredChannel("ffp", "mvt", "gaussian3", H, 0.5, [0.0], [0.5], ffp=([0.0], [0.1])), "`ffp`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", -H, 0.5, [0.0], [0.5]), "`h`"),
    (lambda: ScatteredChannel("gp-asm", "mvt", "gaussian3", H, 0.5, [0.0], [0.5]).laplacian([1.0, 2.0]), "`u`"),
    (lambda: disorder_study(level="medium"), "`level`"),
    (lambda: disorder_study(level="quick", volumes="x", walls=("gp-asm",)), "`volumes`"),
    (lambda: disorder_study(level="quick", eps=()), "`eps`"),
])
def test_bad_input_is_refused(call, match):
    with pytest.raises(InputError, match=match):
        call()


# ----------------------------------------------------------------- full studies
@pytest.mark.slow
def test_full_disorder_study_claims():
    d = disorder_study(level="full")
    rows = {(r.arrangement, r.wall, r.operator, r.field, r.eps): r for r in d.rows}
    for op in OPERATORS:
        for wall in ("gp-asm", "takeda"):
            assert rows["lattice", wall, op, "linear", 0.0].error_wall_linf_mean < 1e-12
            for eps in (0.1, 0.3, 0.5):            # disorder: at the bulk's level, not a wall effect
                r = rows["lattice", wall, op, "linear", eps]
                assert r.ratio_wall_bulk_l2 < 3 and r.ratio_wall_ref_l2 < 3
        for eps in (0.0, 0.1, 0.3, 0.5):
            u = rows["lattice", "gp-u0m", op, "linear", eps]
            assert 0.2 < 0.05 * u.error_wall_l2_mean < 1.5 and u.ratio_wall_bulk_l2 > 3
    dev = {(p.arrangement, p.wall, p.operator, p.eps): abs(p.ek_deviation_mean)
           for p in d.poiseuille}
    for (arr, wall, op, eps), v in dev.items():
        if wall == "gp-asm":
            assert dev[arr, "gp-u0m", op, eps] > 5 * v


@pytest.mark.slow
def test_full_few_neighbours_study_runs():
    d = few_neighbours_study(level="full")
    json.dumps(d.as_dict())
    nb = {(r.kernel, r.dx_over_h, r.eps): r.neighbours_mean for r in d.rows}
    assert nb["gaussian3", 1.0, 0.0] == 24.0 and nb["wendland-c2", 1.0, 0.0] == 8.0


# ----------------------------------------------------------------- records
@pytest.mark.parametrize("name, study", [("disorder_full", DisorderStudy), ("few_neighbours_full", FewNeighboursStudy)])
def test_committed_studies_read_back_exactly(name, study):
    # docs/results was written before the records existed: the records keep its layout and key order
    raw = json.loads((Path(__file__).resolve().parents[2] / "docs" / "results" / f"{name}.json").read_text())
    d = study.from_dict(raw)
    assert d.as_dict() == raw
    assert [list(r.as_dict()) for r in d.rows] == [list(r) for r in raw["rows"]]
    assert [list(p.as_dict()) for p in d.poiseuille] == [list(p) for p in raw["poiseuille"]]


def test_readme_disorder_figures_are_the_committed_study():
    """The README's disorder bullet prints what docs/results/disorder_full.json holds (the full
    study, rerun under -m slow by test_full_disorder_study_claims), at its digits."""
    import collections
    import json
    import re

    import _readme

    text = _readme.sentence("**Disorder**")
    data = json.loads((_readme.ROOT / "docs" / "results" / "disorder_full.json").read_text())
    lattice = [r for r in data["rows"] if r["arrangement"] == "lattice" and r["dx_over_h"] == 0.5
               and r["eps"] is not None and r["field"] == "linear"]
    ratio = [r["ratio_wall_bulk_l2"] for r in lattice if r["wall"] in ("gp-asm", "takeda") and r["eps"] > 0]
    lo, hi = re.search(r"\(ratio ([\d.]+)–([\d.]+)\)", text).groups()
    _readme.assert_as_printed(min(ratio), lo, "ASM/Takeda wall/bulk, lowest")
    _readme.assert_as_printed(max(ratio), hi, "ASM/Takeda wall/bulk, highest")
    for op, name in (("mvt", "MVT"), ("mcgvt", "MCGVT")):
        hrms = [data["meta"]["h"] * r["error_wall_l2_mean"] for r in lattice
                if r["wall"] == "gp-u0m" and r["operator"] == op]
        lo, hi = re.search(rf"([\d.]+)–([\d.]+) with {name}", text).groups()
        _readme.assert_as_printed(min(hrms), lo, f"U0M h·rms, {op}, lowest")
        _readme.assert_as_printed(max(hrms), hi, f"U0M h·rms, {op}, highest")
    dev = collections.defaultdict(dict)
    for r in data["poiseuille"]:
        if r["arrangement"] == "lattice" and r["dx_over_h"] == 0.5 and r["eps"] is not None and r["eps"] <= 0.5:
            dev[r["operator"], r["eps"]][r["wall"]] = r["ek_deviation_mean"]
    ratios = {op: [abs(v["gp-u0m"] / v["gp-asm"]) for (o, _), v in dev.items() if o == op] for op in ("mvt", "mcgvt")}
    (at_least,) = _readme.after("ratio stays ≥ ", text)
    assert min(ratios["mvt"]) >= float(at_least)
    (about,) = _readme.after("(MVT) and ≈ ", text)
    for r in ratios["mcgvt"]:
        _readme.assert_as_printed(r, about, "MCGVT U0M/ASM ratio")
