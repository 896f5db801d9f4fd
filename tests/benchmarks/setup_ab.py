"""A/B ratio of ``simulate``'s set-up (and of a whole 50-step call) between two source trees.

    git archive main | tar -x -C /tmp/main-tree
    python tests/benchmarks/setup_ab.py --a /tmp/main-tree [--b .] [--rounds 3] [--out setup_ab.json]

Each measurement runs in a fresh ``python -c`` child with ``PYTHONPATH`` set to one tree; the
children alternate A, B, A, B, ... per case, and the minimum over the rounds is kept (the
machine is shared: the minimum is the least disturbed run). A child compiles at h = 0.1 first
(outside the timing), then times, at the case's h, a first call of the set-up (everything
``simulate`` does before its first step: ``_check``, ``_plan``, the solver's state) and then a
whole ``simulate`` of 50 steps (each cache of stability bounds emptied first), wall and CPU time.
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import json, sys, time
from sphverify import simulate
from sphverify.scenes import SCENES
from sphverify.solver import stability
from sphverify.solver.simulate import _check, _plan
from sphverify.solver.state import ParticleState, RowState
solver, wall, op, h = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
sc = SCENES.resolve("couette")
def kwargs(h):
    return dict(kernel="gaussian3", h=h, dx_over_h=0.5, start="steady", t_end=50 * 0.125 * h * h / sc.nu,
                dt_factor=0.125, eta2=0.0, allow_unstable=False, save_times=(), tau_max=5.0, solver=solver,
                perturbation=0.0, takeda="images")
def clear():
    getattr(stability, "_BOUNDS", {}).clear()
def setup(h):
    req = _check("couette", wall, op, **kwargs(h))
    plan = _plan(req)
    return {"rows": RowState, "particles": ParticleState}[plan.solver](req.channel,
                                                                       sc.steady(req.channel.lattice.y_rows))
def whole(h):
    k = kwargs(h)
    return simulate("couette", wall, op, kernel="gaussian3", h=h, t_end=k["t_end"], solver=solver)
whole(0.1); setup(0.1)
clear()
w, c = time.perf_counter(), time.process_time()
setup(h)
setup_wall, setup_cpu = time.perf_counter() - w, time.process_time() - c
clear()
w, c = time.perf_counter(), time.process_time()
r = whole(h)
print(json.dumps(dict(setup_wall=setup_wall, setup_cpu=setup_cpu, whole_wall=time.perf_counter() - w,
                      whole_cpu=time.process_time() - c, steps=r.steps, deviation=float(r.deviation[-1]))))
"""

CASES = ([("rows", "gp-u0m", "mvt", h) for h in (0.1, 0.05, 0.02, 0.01, 0.005)]
         + [("particles", "takeda", "mcgvt", h) for h in (0.05, 0.02)])
METRICS = ("setup_wall", "setup_cpu", "whole_wall", "whole_cpu")


def child(tree, case):
    env = {**os.environ, "PYTHONPATH": str(Path(tree).resolve())}
    out = subprocess.run([sys.executable, "-c", CHILD, *map(str, case)], capture_output=True, text=True, env=env,
                         cwd=str(Path(tree).resolve()), check=False)
    if out.returncode != 0:
        raise RuntimeError(f"{tree} {case}:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", required=True, help="the baseline source tree (e.g. an export of main)")
    ap.add_argument("--b", default=".", help="the tree compared with it (default: this one)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out", default="setup_ab.json")
    args = ap.parse_args(argv)
    rows = []
    for case in CASES:
        runs = {"a": [], "b": []}
        for _ in range(args.rounds):
            for side in ("a", "b"):
                runs[side].append(child(getattr(args, side), case))
        best = {side: {m: min(r[m] for r in rs) for m in METRICS} for side, rs in runs.items()}
        row = dict(solver=case[0], wall=case[1], operator=case[2], h=case[3], rounds=args.rounds,
                   steps=runs["b"][0]["steps"], deviation_a=runs["a"][0]["deviation"],
                   deviation_b=runs["b"][0]["deviation"], a=best["a"], b=best["b"],
                   ratio={m: best["a"][m] / best["b"][m] for m in METRICS})
        rows.append(row)
        Path(args.out).write_text(json.dumps(rows, indent=1) + "\n")
        print(f"{case[0]:9s} {case[1]:6s} {case[2]:5s} h={case[3]:<6g} set-up A {best['a']['setup_wall']:.3f} s "
              f"B {best['b']['setup_wall']:.3f} s (cpu {best['a']['setup_cpu']:.3f} / {best['b']['setup_cpu']:.3f}) "
              f"x{row['ratio']['setup_wall']:.1f}; whole A {best['a']['whole_wall']:.3f} B {best['b']['whole_wall']:.3f} "
              f"x{row['ratio']['whole_wall']:.1f}", flush=True)


if __name__ == "__main__":
    main()
