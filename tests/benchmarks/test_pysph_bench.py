"""Optional PySPH 1.0b2 reference benchmarks of the viscous-only Couette scene (issue 4, "Speed").

Same scene and work as test_solver_bench.py: h = 0.02, dx/h = 0.5, 20,000 fluid particles,
Morris-type viscosity (PySPH's LaminarViscosity), PySPH's Gaussian (support 3h), fixed wall
particles, explicit Euler, serial. See tests/benchmarks/pysph_case.py for the case and
docs/pysph_comparison.md for what exactly is compared.

Skipped unless PySPH is installed (``pip install pysph==1.0b2``); the benchmarks also need
``--benchmark-only`` (addopts has ``--benchmark-skip``)::

    pytest tests/benchmarks/test_solver_bench.py tests/benchmarks/test_pysph_bench.py \\
        --benchmark-only -p no:xdist

Both files use the same benchmark groups, so the table shows the two solvers side by side.

Compilation (PySPH generates and compiles C code into ~/.pysph on first use) happens in the
module fixture and is recorded as ``compile_seconds``; it is never inside a timed call.
"""
import numpy as np
import pytest

import _readme

pytest.importorskip("pysph")

import pysph_case as pc  # noqa: E402  (sibling module; rootdir-less tests dir is on sys.path)

H, RATIO, STEPS = 0.02, 0.5, 20


@pytest.fixture(scope="module")
def built():
    """Compile (or load) the PySPH case once; measure its neighbour lists."""
    case = pc.build(H, RATIO)
    stats = pc.neighbour_stats(case)
    return case, stats


def _work_info(case, stats):
    return dict(particles=case.n_fluid, wall_particles=case.n_wall,
                neighbours_per_particle=stats["neighbours"],
                listed_per_particle=stats["evaluated_pairs"] / case.n_fluid,
                pair_evaluations=stats["evaluated_pairs"], unique_pairs=stats["unique_pairs"],
                compile_seconds=case.compile_seconds, kernel="pysph Gaussian (3h)",
                equation="LaminarViscosity eta=%g" % case.eta, nnps="LinkedListNNPS",
                backend="cython serial (use_openmp=False)")


@pytest.mark.benchmark(group="one viscous evaluation, h=0.02")      # the groups of test_solver_bench.py
def test_bench_pysph_one_acceleration(benchmark, built):
    """update_domain + nnps.update + one AccelerationEval.compute (au of all fluid particles)."""
    case, stats = built
    benchmark.pedantic(pc.evaluate_acceleration, args=(case,), rounds=10, iterations=1,
                       warmup_rounds=1)
    nf = case.n_fluid
    au = case.fluid.au[:nf]
    y = case.fluid.y[:nf]
    assert np.isfinite(au).all()
    interior = (y > 3 * H) & (y < 1 - 3 * H)
    # exact linear profile: zero in the bulk but for the r = 3h pairs (kernel cut, ~2e-4)
    assert np.abs(au[interior]).max() < 1e-3
    assert 1.0 < au[y < 0.5 * case.dx + 1e-12].mean() < 1.3   # FFP wall drag on the first row
    mean = benchmark.stats.stats.mean
    info = _work_info(case, stats)
    info.update(us_per_particle=mean / nf * 1e6,
                pair_evaluations_per_second=stats["evaluated_pairs"] / mean,
                unique_pairs_per_second=stats["unique_pairs"] / mean,
                min_us_per_particle=benchmark.stats.stats.min / nf * 1e6)
    benchmark.extra_info.update(info)


@pytest.mark.benchmark(group="20 steps, h=0.02")
def test_bench_pysph_twenty_steps(benchmark, built):
    """20 EulerIntegrator steps from the exact linear profile (a fresh case each round)."""
    case, stats = built
    fresh = {}

    def setup():
        fresh["case"] = pc.build(H, RATIO)      # compiled module is cached: ~0.3 s, not timed
        return (STEPS, fresh["case"]), {}

    benchmark.pedantic(pc.run_steps, setup=setup, rounds=5, iterations=1)
    c = fresh["case"]
    assert c.steps == STEPS
    _, _, dev = pc.velocity_profile(0, c)
    assert np.abs(dev).max() < 1e-2
    nf = c.n_fluid
    mean = benchmark.stats.stats.mean
    info = _work_info(c, stats)
    info.update(steps=STEPS, dt=c.dt, us_per_particle_step=mean / (STEPS * nf) * 1e6,
                min_us_per_particle_step=benchmark.stats.stats.min / (STEPS * nf) * 1e6,
                pair_evaluations_per_second=STEPS * stats["evaluated_pairs"] / mean,
                unique_pairs_per_second=STEPS * stats["unique_pairs"] / mean,
                min_unique_pairs_per_second=STEPS * stats["unique_pairs"] / benchmark.stats.stats.min,
                max_abs_deviation=float(np.abs(dev).max()))
    benchmark.extra_info.update(info)


def test_pysph_case_couette_stays_near_linear(built):
    """Physics check (not a benchmark): 20 steps from u = y stay within 1e-2 of it.

    The deviation is the FFP wall effect (wall particles carry the wall velocity, not the
    linear extension): antisymmetric about y = 1/2, largest in the rows next to the walls,
    ~1e-4 in the interior rows after 20 steps. Rows stay x-uniform and v stays 0.
    """
    c = pc.build(H, RATIO)
    y, u, dev = pc.velocity_profile(STEPS, c)
    nf = c.n_fluid
    assert np.abs(c.fluid.v[:nf]).max() == 0.0
    assert np.abs(dev).max() < 1e-2
    assert np.abs(dev[10:-10]).max() < 1e-3
    np.testing.assert_allclose(dev, -dev[::-1], atol=1e-6)          # antisymmetric
    assert dev[0] > 5e-3 and dev[-1] < -5e-3                       # wall drag, both walls
    # the 20-step row of docs/pysph_comparison.md's "Physics check" table, at its printed digits
    cells = _readme.row(f"{STEPS} (", "docs/pysph_comparison.md")
    _readme.assert_as_printed(float(np.abs(dev).max()), _readme.printed(cells[1])[0], "max |<u> - y|")
    interior = (y > 0.1) & (y < 0.9)
    _readme.assert_as_printed(float(np.abs(dev[interior]).max()), _readme.printed(cells[2])[0],
                              "interior max |<u> - y|")


@pytest.mark.benchmark(group="20 steps, h=0.02, alternated with PySPH")
def test_bench_alternated_with_pysph(benchmark, built):
    """sphverify's serial 20 steps (FFP, MVT, gaussian3: PySPH's scene) and PySPH's, alternated round by round.

    On a shared machine the load drifts between two benchmarks run one after the other; here
    each round times one sphverify run (``_step_jit.run``, threads = 1) and then one PySPH run,
    so both see the same load. The benchmark's own timing is a round (both runs); ``extra_info`` has
    both minima (us per fluid particle-step, unique pairs per second) and their ratio, and
    the ratio of every round.
    """
    import time

    from sphverify.scenes import SCENES
    from sphverify.solver._records import stop_rule, time_step
    from sphverify.solver._step_jit import run
    from sphverify.solver._threads import using_threads
    from sphverify.solver.discrete import Channel

    _, stats = built
    sc = SCENES.resolve("couette", "scene")
    ch = Channel("ffp", "mvt", "gaussian3", H, RATIO, L=sc.L, B=sc.B)
    x0, y, _ = ch.lattice.fluid()
    dt = 0.125 * H * H / sc.nu

    def args():
        return (x0.copy(), y, sc.steady(y).astype(float), ch.ffp._replace(x=ch.ffp.x.copy()), ch.geometry, ch.pair,
                ch.walls(sc.U_bottom, sc.U_top), time_step(sc.nu, sc.G, dt), stop_rule(STEPS, 1.0, 0.0, sc.nc),
                np.empty(STEPS + 1), 0)

    ours, theirs = [], []

    def one_round():
        a = args()
        t0 = time.perf_counter()
        run(*a)
        ours.append(time.perf_counter() - t0)
        theirs.append(pc.run_steps(STEPS, pc.build(H, RATIO))[0])

    with using_threads(1):
        run(*args())                                 # warm the JIT
        benchmark.pedantic(one_round, rounds=7, iterations=1)
    n = y.size * STEPS
    pairs = STEPS * stats["unique_pairs"]
    benchmark.extra_info.update(
        threads=1, particles=y.size, steps=STEPS, unique_pairs=stats["unique_pairs"],
        sphverify_min_us_per_particle_step=min(ours) / n * 1e6,
        pysph_min_us_per_particle_step=min(theirs) / n * 1e6,
        sphverify_max_unique_pairs_per_second=pairs / min(ours), pysph_max_unique_pairs_per_second=pairs / min(theirs),
        ratio_of_minima=min(theirs) / min(ours), ratio_per_round=[p / s for s, p in zip(ours, theirs)])
