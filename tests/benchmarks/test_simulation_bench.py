"""Run time against error of the channel simulations along the h-ladder: particle and row solver.

Poiseuille (the paper's scene, Re = 10) with GP-ASM from the exact steady state to
nu t / B^2 = 0.1 at dx/h = 0.5, MVT and MCGVT, gaussian3. Three benchmarks per case, each
timing what its name says:

- ``test_bench_simulation_whole_call``: ``simulate(...)``, what a user waits for (checks,
  the stability bound, the lattice, the run, the result). The work-precision diagram is drawn
  from these (``extra_info["method"]`` = the solver).
- ``test_bench_simulation_setup``: everything before the first step (``_check`` and ``_plan``:
  validation, the stability eigen-analysis, the lattice).
- ``test_bench_simulation_run``: the state and the time loop of a prepared plan (``_run``);
  ``extra_info["loop_seconds"]`` is the loop alone.

Each stores in ``extra_info`` the error of the run (``error``: max |u - u_exact| / U0 over the
rows), the energy deviation, the steps and which solver ran; ``sphverify bench`` draws them::

    pytest tests/benchmarks/test_simulation_bench.py --benchmark-only -p no:xdist \\
        --benchmark-json=bench-sim.json
    sphverify bench bench-sim.json --out docs/figures/bench-sim

The particle solver stops at h = 0.02 (2,000 steps of 20,000 particles); the row solver goes
on to h = 0.005 (32,000 steps of 400 rows).
"""
import inspect

import pytest

from sphverify import simulate
from sphverify.scenes import PoiseuilleScene
from sphverify.solver.simulate import _check, _plan, _result, _run

SCENE = PoiseuilleScene()
TAU = 0.1
LADDER = {"particles": (0.1, 0.05, 0.04, 0.025, 0.02), "rows": (0.1, 0.05, 0.04, 0.025, 0.02, 0.01, 0.005)}
CASES = [(solver, op, h) for solver, hs in LADDER.items() for op in ("mvt", "mcgvt") for h in hs]
IDS = [f"{s}-{o}-h{h:g}" for s, o, h in CASES]
_DEFAULTS = {n: p.default for n, p in inspect.signature(simulate).parameters.items()
             if p.kind is inspect.Parameter.KEYWORD_ONLY}


def _options(solver, h):
    return {**_DEFAULTS, "h": h, "t_end": TAU / SCENE.nu, "solver": solver}


def _rounds(h):
    return 1 if h < 0.05 else 3


def _record(benchmark, r, solver, operator, h, timed):
    assert r.solver == solver
    err = r.profile_error_linf / SCENE.U0
    assert 0 < err < 0.05                     # GP-ASM converges: 1.4e-2 at h = 0.1 (bulk bias + wall)
    n = r.y.size * round(SCENE.L / r.dx)
    benchmark.extra_info.update(
        case=f"poiseuille gp-asm {operator}", method=solver if timed == "whole call" else f"{solver}, {timed}",
        timed=timed, kernel_id=r.kernel, h=h, dx=r.dx, particles=n, rows=r.y.size, steps=r.steps,
        error=err, deviation=float(r.deviation[-1]), bulk_bias=r.bulk_bias, loop_seconds=r.wall_time,
        us_per_step=r.wall_time / r.steps * 1e6, us_per_particle_step=r.wall_time / (r.steps * n) * 1e6)


def _warm(solver, operator):
    simulate("poiseuille", "gp-asm", operator, h=0.1, t_end=0.01, solver=solver)      # the JIT


@pytest.mark.benchmark(group="poiseuille gp-asm to nu t/B^2 = 0.1: whole call")
@pytest.mark.parametrize("solver, operator, h", CASES, ids=IDS)
def test_bench_simulation_whole_call(benchmark, solver, operator, h):
    _warm(solver, operator)
    r = benchmark.pedantic(simulate, args=("poiseuille", "gp-asm", operator), kwargs=_options(solver, h),
                           rounds=_rounds(h), iterations=1)
    _record(benchmark, r, solver, operator, h, "whole call")


@pytest.mark.benchmark(group="poiseuille gp-asm to nu t/B^2 = 0.1: set-up")
@pytest.mark.parametrize("solver, operator, h", CASES, ids=IDS)
def test_bench_simulation_setup(benchmark, solver, operator, h):
    _warm(solver, operator)

    def setup_only():
        req = _check("poiseuille", "gp-asm", operator, **_options(solver, h))
        return req, _plan(req)

    req, plan = benchmark.pedantic(setup_only, rounds=_rounds(h), iterations=1)
    _record(benchmark, _result(req, plan, _run(req, plan)), solver, operator, h, "set-up")


@pytest.mark.benchmark(group="poiseuille gp-asm to nu t/B^2 = 0.1: run (state and loop)")
@pytest.mark.parametrize("solver, operator, h", CASES, ids=IDS)
def test_bench_simulation_run(benchmark, solver, operator, h):
    _warm(solver, operator)
    prepared = {}

    def setup():
        req = _check("poiseuille", "gp-asm", operator, **_options(solver, h))
        prepared.update(req=req, plan=_plan(req))
        return (req, prepared["plan"]), {}

    run = benchmark.pedantic(_run, setup=setup, rounds=_rounds(h), iterations=1)
    _record(benchmark, _result(prepared["req"], prepared["plan"], run), solver, operator, h, "run")
