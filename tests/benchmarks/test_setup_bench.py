"""``simulate`` taken apart along the h-ladder: the set-up, the loop and the whole call, timed separately.

The set-up is everything before the first step: the checks and the channel (``_check``), the
plan with the stability bound (``_plan``) and the solver's state; the stability cache is
emptied before every round, so each round is a first call at a new h. The loop is 50 steps
of the solver on a fresh state; the whole call is ``simulate`` with the same 50 steps (cache
emptied too). Compilation is outside the timings (a warm-up at h = 0.1). Each benchmark
stores the step count and the error of its run in ``extra_info`` (``error``: the energy
deviation |E_k - E_exact| / E_exact after the 50 steps)::

    pytest tests/benchmarks/test_setup_bench.py --benchmark-only -p no:xdist \\
        --benchmark-json=setup.json

Couette (the issue's GP-U0M case and two others), dx/h = 0.5, gaussian3; the particle solver's
loop and whole call stop at h = 0.02 (the set-up goes on to h = 0.005).
"""
import numpy as np
import pytest

from sphverify import simulate
from sphverify.scenes import SCENES
from sphverify.solver import stability
from sphverify.solver.simulate import _check, _plan
from sphverify.solver.state import ParticleState, RowState

STEPS = 50
DT_FACTOR = 0.125
LADDER = (0.1, 0.05, 0.02, 0.01, 0.005)
LOOP_LADDER = {"rows": LADDER, "particles": (0.1, 0.05, 0.02)}
MODELS = (("gp-u0m", "mvt"), ("gp-asm", "mcgvt"), ("takeda", "mvt"))
STATES = {"rows": RowState, "particles": ParticleState}
SCENE = "couette"
NU = SCENES.resolve(SCENE).nu


def _kwargs(h, solver):
    return dict(kernel="gaussian3", h=h, dx_over_h=0.5, start="steady", t_end=STEPS * DT_FACTOR * h * h / NU,
                dt_factor=DT_FACTOR, eta2=0.0, allow_unstable=False, save_times=(), tau_max=5.0,
                solver=solver, perturbation=0.0, takeda="images")


def _setup(wall, op, h, solver):
    """What ``simulate`` does before its first step: the request, the plan, the state."""
    req = _check(SCENE, wall, op, **_kwargs(h, solver))
    plan = _plan(req)
    state = STATES[plan.solver](req.channel, req.scene.steady(req.channel.lattice.y_rows))
    return req, plan, state


def _simulate(wall, op, h, solver):
    kw = _kwargs(h, solver)
    return simulate(SCENE, wall, op, kernel=kw["kernel"], h=h, t_end=kw["t_end"], dt_factor=DT_FACTOR,
                    solver=solver)


_RESULTS = {}


def _result(wall, op, h, solver):
    """The whole call's result of a case (run once per session): its steps and error."""
    key = (wall, op, h, solver)
    if key not in _RESULTS:
        _RESULTS[key] = _simulate(wall, op, h, solver)
    return _RESULTS[key]


def _warm(wall, op, solver):
    _simulate(wall, op, 0.1, solver)


def _record(benchmark, part, wall, op, h, solver):
    r = _result(wall, op, h, solver)
    err = abs(float(r.deviation[-1]))
    assert r.steps == STEPS and np.isfinite(err)
    benchmark.extra_info.update(case=f"{SCENE} {wall} {op} {part}", method=f"{solver} {part}", kernel_id=r.kernel,
                                h=h, rows=r.y.size, particles=r.y.size * round(SCENES.resolve(SCENE).L / r.dx),
                                steps=r.steps,
                                error=err, part=part, solver=solver)


SETUP_CASES = [(w, o, h, s) for s in ("rows", "particles") for w, o in MODELS for h in LADDER]
LOOP_CASES = [(w, o, h, s) for s, hs in LOOP_LADDER.items() for w, o in MODELS for h in hs]


def _ids(cases):
    return [f"{s}-{w}-{o}-h{h:g}" for w, o, h, s in cases]


@pytest.mark.benchmark(group="simulate set-up (first call at each h)")
@pytest.mark.parametrize("wall, op, h, solver", SETUP_CASES, ids=_ids(SETUP_CASES))
def test_bench_setup(benchmark, wall, op, h, solver):
    _warm(wall, op, solver)
    benchmark.pedantic(_setup, args=(wall, op, h, solver), setup=stability._BOUNDS.clear, rounds=5,
                       iterations=1)
    _record(benchmark, "set-up", wall, op, h, solver)


@pytest.mark.benchmark(group="simulate loop (50 steps)")
@pytest.mark.parametrize("wall, op, h, solver", LOOP_CASES, ids=_ids(LOOP_CASES))
def test_bench_loop(benchmark, wall, op, h, solver):
    _warm(wall, op, solver)
    req, plan, _ = _setup(wall, op, h, solver)
    sc = req.scene
    e0 = sc.kinetic_energy_exact()

    def fresh():
        state = STATES[plan.solver](req.channel, sc.steady(req.channel.lattice.y_rows))
        return (state, np.empty(plan.n_total + 1)), {}

    def loop(state, energy):
        energy[0] = state.kinetic_energy()
        return state.advance(plan.n_total, (sc.U_bottom, sc.U_top), sc.nu, sc.G, plan.dt, e0, 0.0, sc.nc,
                             energy, 0)

    done = benchmark.pedantic(loop, setup=fresh, rounds=3 if h >= 0.02 else 1, iterations=1)
    assert done[0] == plan.n_total == STEPS
    _record(benchmark, "loop", wall, op, h, solver)


@pytest.mark.benchmark(group="simulate whole call (50 steps)")
@pytest.mark.parametrize("wall, op, h, solver", LOOP_CASES, ids=_ids(LOOP_CASES))
def test_bench_whole(benchmark, wall, op, h, solver):
    _warm(wall, op, solver)
    r = benchmark.pedantic(_simulate, args=(wall, op, h, solver), setup=stability._BOUNDS.clear,
                           rounds=3 if h >= 0.02 else 1, iterations=1)
    assert r.steps == STEPS
    _record(benchmark, "whole", wall, op, h, solver)
