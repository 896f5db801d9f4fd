"""Benchmarks of the channel solver at h = 0.02, dx/h = 0.5 (20,000 fluid particles, 108 neighbours each).

Skipped by default (addopts ``--benchmark-skip``); run with ``--benchmark-only``. Side by side with
PySPH running the same work, in one process (the machine is shared: compare ratios from one run)::

    pytest tests/benchmarks/test_solver_bench.py tests/benchmarks/test_pysph_bench.py \\
        --benchmark-only -p no:xdist

Both files put their benchmarks in the same two groups ("one viscous evaluation, h=0.02" and
"20 steps, h=0.02"), so pytest-benchmark's table shows each PySPH time next to sphverify's with
the ratio in brackets. Each benchmark warms the JIT first, asserts that the timed result is right and stores the work
done in ``extra_info``:

- ``neighbours_per_particle``: lattice offsets with 0 < r < 3h, 108 at dx/h = 0.5 (fluid or wall
  source: every particle has 108, the wall rows continue the lattice);
- ``unique_pairs``: interacting physical pairs per evaluation, each counted once: fluid-fluid
  pairs / 2 + fluid-wall pairs (wall sources: FFP rows or GP-ASM ghosts, which sit on the same
  lattice rows), counted from the lattice offsets (:func:`_lattice_pairs`), 1,107,400 here, the
  same count as PySPH's ``unique_pairs`` in test_pysph_bench.py;
- ``unique_pairs_per_second`` (serial: also per core), ``us_per_particle`` /
  ``us_per_particle_step`` (mean time / fluid particles [/ steps]), and their ``min_`` twins.
"""
import numba
import numpy as np
import pytest

from sphverify.scenes import SCENES
from sphverify.solver._records import stop_rule, time_step
from sphverify.solver._step_jit import evaluate, run
from sphverify.solver._threads import THREADING_LAYER, using_threads
from sphverify.solver.discrete import Channel

H, RATIO, STEPS = 0.02, 0.5, 20


def _lattice_pairs(nx, ny, ratio=RATIO, support=3.0, rtol=1e-10):
    """(neighbours per particle, ordered fluid-fluid pairs, fluid-wall pairs) of the channel lattice.

    Offsets (i, k) != 0 with (i^2 + k^2) ratio^2 < support^2 (1 - rtol) (the solver's open edge:
    the 36 = 6^2 offsets at exactly r = 3h do not count); the partner row j + k is fluid if it
    lies in 0..ny-1, else a wall source (the 6 wall rows beyond each wall continue the lattice).
    """
    m = int(support / ratio) + 1
    i, k = np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1), indexing="ij")
    q2 = (i * i + k * k) * ratio**2
    keep = (q2 > 0) & (q2 < support**2 * (1 - rtol))
    rows = np.arange(ny)[:, None] + k[keep][None, :]
    fluid = (rows >= 0) & (rows < ny)
    return int(keep.sum()), int(nx * fluid.sum()), int(nx * (~fluid).sum())


def _work(ch):
    lat = ch.lattice
    nb, ff, fw = _lattice_pairs(lat.nx, lat.ny)
    return dict(particles=lat.n, neighbours_per_particle=nb, unique_pairs=ff // 2 + fw,
                fluid_fluid_pairs=ff // 2, fluid_wall_pairs=fw)


def test_lattice_pair_count_is_108_neighbours_per_particle():
    nb, ff, fw = _lattice_pairs(200, 100)
    assert nb == 108 and ff + fw == 108 * 20_000
    assert ff // 2 + fw == 1_107_400


@pytest.mark.benchmark(group="one viscous evaluation, h=0.02")
@pytest.mark.parametrize("wall", ["gp-asm", "ffp"])
@pytest.mark.parametrize("op", ["mvt", "mcgvt"])
def test_bench_one_viscous_evaluation(benchmark, op, wall):
    ch = Channel(wall, op, "gaussian3", H, RATIO)
    x, y, _ = ch.lattice.fluid()
    u = y.copy()                                   # Couette: L u = 0 in the bulk of the unsheared lattice
    out, flux = np.empty(y.size), np.zeros(2)
    args = (x, y, u, ch.ffp, ch.geometry, ch.pair, ch.walls(0.0, 1.0), out, flux)
    benchmark.pedantic(evaluate, args=args, rounds=10, iterations=1, warmup_rounds=1)
    bulk = (y > 3 * H) & (y < 1 - 3 * H)
    assert np.abs(out[bulk]).max() < 1e-9
    if wall == "gp-asm":                           # exact for the linear profile
        assert np.abs(out).max() < 1e-9
    info = _work(ch)
    st = benchmark.stats.stats
    info.update(us_per_particle=st.mean / y.size * 1e6, min_us_per_particle=st.min / y.size * 1e6,
                unique_pairs_per_second=info["unique_pairs"] / st.mean)
    benchmark.extra_info.update(info)


THREADS = sorted({1, 2} & set(range(1, numba.config.NUMBA_NUM_THREADS + 1)))


@pytest.mark.benchmark(group="20 steps, h=0.02")
@pytest.mark.parametrize("threads", THREADS)
@pytest.mark.parametrize("wall", ["gp-asm", "ffp"])
def test_bench_twenty_steps(benchmark, wall, threads):
    """20 explicit Euler steps (``_step_jit.run``) of Couette from u = y, a fresh state each round.

    The same work as test_pysph_bench.py::test_bench_pysph_twenty_steps: dt = 0.125 h^2/nu, the
    wall sources and neighbours rebuilt every step; the setup (fresh arrays) is not timed.
    ``threads`` = 1 is the serial figure (PySPH's case is serial); 2 the parallel pair loop
    (``threading_layer`` in ``extra_info``).
    """
    sc = SCENES.resolve("couette", "scene")
    ch = Channel(wall, "mvt", "gaussian3", H, RATIO, L=sc.L, B=sc.B)
    x0, y, _ = ch.lattice.fluid()
    dt = 0.125 * H * H / sc.nu
    state = {}

    def setup():
        state["x"], state["u"], state["ffp_x"] = x0.copy(), sc.steady(y).astype(float), ch.ffp[0].copy()
        energy = np.empty(STEPS + 1)
        return (state["x"], y, state["u"], ch.ffp._replace(x=state["ffp_x"]), ch.geometry, ch.pair,
                ch.walls(sc.U_bottom, sc.U_top), time_step(sc.nu, sc.G, dt), stop_rule(STEPS, 1.0, 0.0, sc.nc),
                energy, 0), {}

    with using_threads(threads):
        run(*setup()[0])                           # warm the JIT
        steps, bad_step, _, _ = benchmark.pedantic(run, setup=setup, rounds=5, iterations=1)
    assert steps == STEPS and bad_step == -1
    dev = state["u"] - y
    if wall == "gp-asm":                           # exact to rounding but for the q = 3 kernel cut
        assert np.abs(dev).max() < 1e-6
    else:                                          # FFP wall drag, as in PySPH's case
        assert np.abs(dev).max() < 1e-2
    info = _work(ch)
    st = benchmark.stats.stats
    n = y.size
    info.update(steps=STEPS, dt=dt, threads=threads, threading_layer=THREADING_LAYER,
                us_per_particle_step=st.mean / (STEPS * n) * 1e6,
                min_us_per_particle_step=st.min / (STEPS * n) * 1e6,
                unique_pairs_per_second=STEPS * info["unique_pairs"] / st.mean,
                min_unique_pairs_per_second=STEPS * info["unique_pairs"] / st.min,
                max_abs_deviation=float(np.abs(dev).max()))
    benchmark.extra_info.update(info)


@pytest.mark.benchmark(group="20 steps, h=0.02")
@pytest.mark.parametrize("wall", ["gp-asm", "ffp"])
def test_bench_twenty_steps_rows(benchmark, wall):
    """The same 20 steps with the row-reduced solver (``_rows_jit.run_rows``, 100 rows), a fresh state each round.

    Records the largest difference of the final velocity from the particle solver's (run once here).
    """
    from sphverify.solver.state import ParticleState, RowState

    sc = SCENES.resolve("couette", "scene")
    ch = Channel(wall, "mvt", "gaussian3", H, RATIO, L=sc.L, B=sc.B)
    u0 = sc.steady(ch.lattice.y_rows)
    dt = 0.125 * H * H / sc.nu
    uw = (sc.U_bottom, sc.U_top)
    state = {}

    def setup():
        state["s"] = RowState(ch, u0)
        return (STEPS, uw, sc.nu, sc.G, dt, 1.0, 0.0, sc.nc, np.empty(STEPS + 1), 0), {}

    def advance(*args):
        return state["s"].advance(*args)

    advance(*setup()[0])                           # warm the JIT
    steps, bad_step, _, _ = benchmark.pedantic(advance, setup=setup, rounds=20, iterations=1)
    assert steps == STEPS and bad_step == -1
    parts = ParticleState(ch, u0)
    parts.advance(STEPS, uw, sc.nu, sc.G, dt, 1.0, 0.0, sc.nc, np.empty(STEPS + 1), 0)
    diff = float(np.abs(parts.row_velocity() - state["s"].u).max())
    assert diff < 1e-12
    st = benchmark.stats.stats
    n = ch.lattice.n
    benchmark.extra_info.update(
        solver="rows", rows=ch.lattice.ny, particles=n, steps=STEPS, dt=dt,
        us_per_step=st.mean / STEPS * 1e6, us_per_particle_step=st.mean / (STEPS * n) * 1e6,
        min_us_per_particle_step=st.min / (STEPS * n) * 1e6, max_abs_diff_from_particles=diff)
