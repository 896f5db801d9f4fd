"""Run time against error of the channel simulations along the h-ladder: particle and row solver.

Poiseuille (the paper's scene, Re = 10) with GP-ASM from the exact steady state to
nu t / B^2 = 0.1 at dx/h = 0.5, MVT and MCGVT, gaussian3. Each benchmark stores in
``extra_info`` the error of what it timed (``error``: max |u - u_exact| / U0 over the
rows, the curve of the work-precision diagram), the energy deviation, the steps, the
time per step and which solver ran; ``sphverify bench`` draws them::

    pytest tests/benchmarks/test_simulation_bench.py --benchmark-only -p no:xdist \\
        --benchmark-json=bench-sim.json
    sphverify bench bench-sim.json --out docs/figures/bench-sim

The particle solver stops at h = 0.02 (2,000 steps of 20,000 particles, ~15 s); the row
solver goes on to h = 0.005 (32,000 steps of 400 rows).
"""
import pytest

from sphverify import simulate
from sphverify.scenes import PoiseuilleScene

SCENE = PoiseuilleScene()
TAU = 0.1
LADDER = {"particles": (0.1, 0.05, 0.04, 0.025, 0.02), "rows": (0.1, 0.05, 0.04, 0.025, 0.02, 0.01, 0.005)}
CASES = [(solver, op, h) for solver, hs in LADDER.items() for op in ("mvt", "mcgvt") for h in hs]


@pytest.mark.benchmark(group="poiseuille gp-asm to nu t/B^2 = 0.1")
@pytest.mark.parametrize("solver, operator, h", CASES, ids=[f"{s}-{o}-h{h:g}" for s, o, h in CASES])
def test_bench_simulation_ladder(benchmark, solver, operator, h):
    def go():
        return simulate("poiseuille", "gp-asm", operator, h=h, t_end=TAU / SCENE.nu, solver=solver)

    simulate("poiseuille", "gp-asm", operator, h=0.1, t_end=0.01, solver=solver)      # warm the JIT
    r = benchmark.pedantic(go, rounds=1 if h < 0.05 else 3, iterations=1)
    assert r.solver == solver
    err = r.profile_error_linf / SCENE.U0
    assert 0 < err < 0.05                     # GP-ASM converges: 1.4e-2 at h = 0.1 (bulk bias + wall)
    n = r.y.size * round(SCENE.L / r.dx)
    benchmark.extra_info.update(
        case=f"poiseuille gp-asm {operator}", method=f"{solver}", kernel_id=r.kernel, h=h, dx=r.dx,
        particles=n, rows=r.y.size, steps=r.steps, error=err, deviation=float(r.deviation[-1]),
        bulk_bias=r.bulk_bias, us_per_step=r.wall_time / r.steps * 1e6,
        us_per_particle_step=r.wall_time / (r.steps * n) * 1e6, loop_seconds=r.wall_time)
