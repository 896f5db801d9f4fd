"""Time and peak memory of the channel runs along the h-ladder, each case in a fresh process.

    python tests/benchmarks/scale_ladder.py [--out scale.json] [--quick]

Row solver: h = 0.1 ... 0.005 (dx/h = 0.5), Couette and Poiseuille, GP-ASM and GP-U0M, MVT,
from the exact steady state to the paper's stopping criterion (and, for Poiseuille, to
nu t / B^2 = 1 as well). Particle solver: the same to the criterion for h >= 0.02; at
h = 0.01 (80,000 fluid particles) a fixed 1,000 steps, for the time per step and the peak memory
(memory does not grow with the step count: the energy history is 8 bytes per step).

Each case runs in its own ``python -c`` child, so that ``ru_maxrss`` (the child's peak resident
set, numba's allocations and the JIT included) belongs to that case alone; the table is
rewritten after each case (an interrupted run keeps what finished).
"""
import argparse
import json
import os
import subprocess
import sys
import time

CHILD = r"""
import json, resource, sys, time
from sphverify import simulate
from sphverify.scenes import SCENES
solver, scene, wall, h, tau, steps = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5], sys.argv[6]
sc = SCENES.resolve(scene, "scene")
simulate(scene, wall, "mvt", h=0.1, t_end=0.01, solver=solver)          # JIT outside the timing
kw = {}
if tau != "none":
    kw["t_end"] = float(tau) * sc.B**2 / sc.nu
if steps != "none":
    kw["t_end"] = int(steps) * 0.125 * h * h / sc.nu
t0 = time.perf_counter()
r = simulate(scene, wall, "mvt", h=h, solver=solver, **kw)
total = time.perf_counter() - t0
n = r.y.size * round(sc.L / r.dx)
scale = getattr(sc, "U0", 1.0)
print(json.dumps(dict(solver=solver, scene=scene, wall=wall, h=h, particles=n, rows=r.y.size, steps=r.steps,
    t_final_tau=r.times[-1] * sc.nu / sc.B**2, stopped_by=r.stopped_by, deviation=float(r.deviation[-1]),
    profile_error=float(r.profile_error_linf / scale), loop_seconds=r.wall_time, total_seconds=total,
    us_per_step=r.wall_time / max(r.steps, 1) * 1e6,
    max_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)))
"""

ROWS_H = (0.1, 0.05, 0.04, 0.025, 0.02, 0.01, 0.005)
PARTICLES_H = (0.1, 0.05, 0.04, 0.025, 0.02)


def cases(quick):
    rows_h = ROWS_H[:3] if quick else ROWS_H
    parts_h = PARTICLES_H[:2] if quick else PARTICLES_H
    for scene in ("couette", "poiseuille"):
        for wall in ("gp-asm", "gp-u0m"):
            for h in rows_h:
                yield ("rows", scene, wall, h, "none", "none")
                if scene == "poiseuille":
                    yield ("rows", scene, wall, h, "1", "none")
            for h in parts_h:
                yield ("particles", scene, wall, h, "none", "none")
    if not quick:
        yield ("particles", "poiseuille", "gp-asm", 0.01, "none", "1000")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="scale.json")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    done = []
    if os.path.exists(args.out):
        done = json.load(open(args.out))
    seen = {(d["solver"], d["scene"], d["wall"], d["h"], d.get("tau", "none"), d.get("fixed_steps", "none"))
            for d in done}
    for case in cases(args.quick):
        if case in seen:
            continue
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", CHILD, *map(str, case)], capture_output=True, text=True)
        if out.returncode != 0:
            print("FAILED", case, out.stderr[-2000:], file=sys.stderr)
            continue
        row = json.loads(out.stdout.strip().splitlines()[-1])
        row.update(tau=case[4], fixed_steps=case[5], process_seconds=time.perf_counter() - t0)
        done.append(row)
        tmp = args.out + ".tmp"
        with open(tmp, "w") as f:
            json.dump(done, f, indent=1)
        os.replace(tmp, args.out)
        print(f"{row['solver']:9s} {row['scene']:10s} {row['wall']:6s} h={row['h']:<6g} tau={case[4]:4s} "
              f"steps={row['steps']:7d} {row['stopped_by']:9s} dev={row['deviation']:+.3e} "
              f"err={row['profile_error']:.2e} loop={row['loop_seconds']:8.2f}s "
              f"{row['us_per_step']:9.1f}us/step rss={row['max_rss_mb']:.0f}MB", flush=True)


if __name__ == "__main__":
    main()
