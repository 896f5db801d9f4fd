"""What each skip of the particle solver saves, at h = 0.02, dx/h = 0.5, gaussian3, MVT (20,000 fluid particles).

Skipped by default (addopts ``--benchmark-skip``); run with::

    python -m pytest tests/benchmarks/test_skip_bench.py --benchmark-only -p no:xdist

Each group times one skip on and off (``sphverify.solver.discrete.Skips``; all other skips off),
from the exact steady profile, a fresh state each round (the setup is not timed). ``extra_info``
records ``us_per_particle_step`` (mean) and ``min_us_per_particle_step`` (fastest round), and
``max_rel_diff``: max |u - u_off| / max |u_off| of the timed run's velocities against the run with
the skip off (positions too: ``max_x_diff``, periodic, absolute). The reuse group also records
``builds``, ``steps_per_build`` and ``longest_build`` (steps on one neighbour structure), and
``fluid_candidates_per_particle`` (per step). The machine is shared: compare on/off within one run.
"""
import numpy as np
import pytest

from sphverify.scenes import SCENES, CouetteScene
from sphverify.solver._records import new_stats
from sphverify.solver.discrete import Channel, Skips

H, RATIO, STEPS, ROUNDS = 0.02, 0.5, 20, 3
#: The reuse runs are longer, so that a build can last (a skin of h lasts ~170 Couette steps).
REUSE_STEPS, REUSE_ROUNDS = 200, 1
NONE = Skips.none()

_reference = {}


def _scene(name):
    return CouetteScene(Uw=0.0) if name == "couette-at-rest" else SCENES.resolve(name, "scene")


def _runner(scene, wall, skips, steps):
    sc = _scene(scene)
    ch = Channel(wall, "mvt", "gaussian3", H, RATIO, L=sc.L, B=sc.B, physics=sc.physics, skips=skips)
    x0, y, _ = ch.lattice.fluid()
    dt = 0.125 * H * H / sc.nu
    state = {}

    def setup():
        state["x"], state["u"], state["ffp_x"] = x0.copy(), sc.steady(y).astype(float), ch.ffp[0].copy()
        state["stats"] = new_stats()
        energy = np.empty(steps + 1)
        return (state["x"], y, state["u"], state["ffp_x"], (sc.U_bottom, sc.U_top), sc.nu, sc.G, dt, steps,
                1.0, 0.0, sc.nc, energy, 0, state["stats"]), {}

    return ch, setup, state


def _off_result(scene, wall, steps):
    key = (scene, wall, steps)
    if key not in _reference:
        ch, setup, state = _runner(scene, wall, NONE, steps)
        ch.advance(*setup()[0])
        _reference[key] = (state["x"].copy(), state["u"].copy(), ch.lattice.L)
    return _reference[key]


def _bench(benchmark, scene, wall, skips, steps=STEPS, rounds=ROUNDS):
    ch, setup, state = _runner(scene, wall, skips, steps)
    warm = list(setup()[0])
    warm[8] = 2
    ch.advance(*warm)                                         # warm the JIT (compiled per type, not per steps)
    done, bad, _, _ = benchmark.pedantic(ch.advance, setup=setup, rounds=rounds, iterations=1)
    assert done == steps and bad == -1
    x0, u0, L = _off_result(scene, wall, steps)
    du = float(np.abs(state["u"] - u0).max())
    rel = du / float(np.abs(u0).max()) if np.abs(u0).max() > 0 else du      # at rest: absolute
    gap = float(np.abs((state["x"] - x0 + 0.5 * L) % L - 0.5 * L).max())
    assert rel <= 1e-13 and gap <= 1e-13 * L
    st, s = benchmark.stats.stats, state["stats"]
    n = x0.size
    benchmark.extra_info.update(
        scene=scene, wall=wall, steps=steps, particles=n,
        us_per_particle_step=st.mean / (steps * n) * 1e6, min_us_per_particle_step=st.min / (steps * n) * 1e6,
        max_rel_diff=rel, max_x_diff=gap,
        builds=int(s["builds"]), steps_per_build=float(s["steps"] / s["builds"]),
        longest_build=int(s["longest"]),
        fluid_candidates_per_particle=float(s["fluid_candidates"] / (s["steps"] * n)),
        wall_loop_particles_per_step=float(s["wall_particles"] / s["steps"]),
        wall_candidates_per_step=float(s["wall_candidates"] / s["steps"]))
    return state


@pytest.mark.benchmark(group="far-wall skip (Couette)")
@pytest.mark.parametrize("on", [True, False], ids=["on", "off"])
@pytest.mark.parametrize("wall", ["gp-asm", "takeda"])
def test_bench_far_wall_skip(benchmark, wall, on):
    _bench(benchmark, "couette", wall, Skips(far_walls=on, body_force=False, positions=False, wall_positions=False))


@pytest.mark.benchmark(group="body-force skip (Couette, G = 0)")
@pytest.mark.parametrize("on", [True, False], ids=["on", "off"])
def test_bench_body_force_skip(benchmark, on):
    _bench(benchmark, "couette", "gp-asm", Skips(far_walls=False, body_force=on, positions=False,
                                                 wall_positions=False))


@pytest.mark.benchmark(group="position skip (Couette, Uw = 0: particles at rest)")
@pytest.mark.parametrize("on", [True, False], ids=["on", "off"])
def test_bench_position_skip(benchmark, on):
    _bench(benchmark, "couette-at-rest", "gp-asm", Skips(far_walls=False, body_force=False, positions=on,
                                                         wall_positions=False))


@pytest.mark.benchmark(group="wall-position skip (Poiseuille, FFP: gp-asm has no wall particles)")
@pytest.mark.parametrize("on", [True, False], ids=["on", "off"])
def test_bench_wall_position_skip(benchmark, on):
    _bench(benchmark, "poiseuille", "ffp", Skips(far_walls=False, body_force=False, positions=False,
                                                 wall_positions=on))


@pytest.mark.benchmark(group="neighbour reuse (Verlet skin), 200 steps")
@pytest.mark.parametrize("skin_h", [None, 0.0, 0.1, 0.25, 0.5, 1.0], ids=lambda s: "off" if s is None else f"{s}h")
@pytest.mark.parametrize("scene", ["couette", "poiseuille"])
def test_bench_neighbour_reuse(benchmark, scene, skin_h):
    skin = None if skin_h is None else skin_h * H
    _bench(benchmark, scene, "gp-asm", Skips(far_walls=False, body_force=False, positions=False, wall_positions=False,
                                             verlet_skin=skin), steps=REUSE_STEPS, rounds=REUSE_ROUNDS)
    benchmark.extra_info.update(skin=skin)
