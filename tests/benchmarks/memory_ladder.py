"""Peak resident memory of ``simulate`` along the h-ladder, both solvers, each case in a fresh process.

    python tests/benchmarks/memory_ladder.py [--out docs/results/memory] [--quick] [--warm] [--solvers rows]

Each case runs in its own ``python -c`` child, so that ``ru_maxrss`` (the child's peak resident
set) belongs to that case alone: Python, numpy, numba, the compilation of what the case runs and
its arrays. The child also reads its resident set after the imports (``import_mb``); ``data_mb``
is the peak above that of the same solver, scene and wall at h = 0.1 (the part that grows with
1/h). ``--warm`` runs every case once before measuring it in a second fresh process (where
sphverify caches compiled code across processes, the measured child then loads it instead of
compiling). Writes ``<out>.json`` and ``<out>.md``, rewritten after each case.

Cases: Couette GP-U0M and Poiseuille GP-ASM, MVT, gaussian3, dx/h = 0.5, from the exact steady
state; the row solver at h = 0.1 ... 0.005 to the paper's stopping criterion, the particle
solver a fixed 20 steps (memory does not grow with the step count: the energy history is
8 bytes per step) at h = 0.1 ... 0.005.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

CHILD = r"""
import json, resource, sys, time
def rss_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * resource.getpagesize() / 2**20
from sphverify import simulate
from sphverify.scenes import SCENES
import_mb = rss_mb()
solver, scene, wall, h, steps = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5]
sc = SCENES.resolve(scene, "scene")
kw = {} if steps == "criterion" else {"t_end": int(steps) * 0.125 * h * h / sc.nu}
t0 = time.perf_counter()
r = simulate(scene, wall, "mvt", h=h, solver=solver, **kw)
print(json.dumps(dict(solver=solver, scene=scene, wall=wall, h=h, run=steps, rows=r.y.size,
    particles=r.y.size * round(sc.L / r.dx), steps=r.steps, deviation=float(r.deviation[-1]),
    seconds=time.perf_counter() - t0, import_mb=import_mb,
    peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)))
"""

LADDER = (0.1, 0.05, 0.02, 0.01, 0.005)
SCENES = (("couette", "gp-u0m"), ("poiseuille", "gp-asm"))


RUNS = {"rows": "criterion", "particles": "20"}


def cases(quick, solvers=tuple(RUNS)):
    hs = LADDER[:3] if quick else LADDER
    for solver in solvers:
        run = RUNS[solver]
        for scene, wall in SCENES:
            for h in hs:
                yield solver, scene, wall, h, run


def measure(case, warm):
    """The child's JSON record of `case` (run twice with `warm`, the second measured)."""
    args = [sys.executable, "-c", CHILD, *map(str, case)]
    for _ in range(2 if warm else 1):
        out = subprocess.run(args, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"case {case} failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def markdown(records, warm) -> str:
    """The table of `records` (with ``data_mb``)."""
    lines = ["# Peak memory along the h-ladder", "",
             "`python tests/benchmarks/memory_ladder.py" + (" --warm" if warm else "") + "` (each case in a fresh "
             "process; dx/h = 0.5, gaussian3, MVT, from the exact steady state; rows: to the paper's "
             "stopping criterion; particles: 20 steps). `import MB`: resident after `from sphverify import "
             "simulate`; `peak MB`: the process's ru_maxrss (compiling what the case runs included); "
             "`data MB`: the peak above that of h = 0.1 for the same solver, scene and wall.", "",
             "| solver | scene | wall | h | rows | particles | steps | import MB | peak MB | data MB |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in records:
        lines.append(f"| {r['solver']} | {r['scene']} | {r['wall']} | {r['h']:g} | {r['rows']} | {r['particles']} | "
                     f"{r['steps']} | {r['import_mb']:.0f} | {r['peak_mb']:.0f} | {r['data_mb']:.0f} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="memory", help="path without suffix of the .json and .md written")
    ap.add_argument("--quick", action="store_true", help="h = 0.1, 0.05, 0.02 only")
    ap.add_argument("--warm", action="store_true", help="run each case once before measuring it")
    ap.add_argument("--solvers", default=",".join(RUNS), help="comma-separated: rows, particles (default both)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    records = []
    for case in cases(args.quick, tuple(args.solvers.split(","))):
        rec = measure(case, args.warm)
        base = next((r["peak_mb"] for r in records if (r["solver"], r["scene"], r["wall"], r["h"])
                     == (rec["solver"], rec["scene"], rec["wall"], LADDER[0])), rec["peak_mb"])
        rec["data_mb"] = rec["peak_mb"] - base
        rec["warm"] = args.warm
        records.append(rec)
        out.with_suffix(".json").write_text(json.dumps(records, indent=1) + "\n")
        out.with_suffix(".md").write_text(markdown(records, args.warm))
        print(f"{rec['solver']:9s} {rec['scene']:10s} {rec['wall']:6s} h={rec['h']:<6g} peak {rec['peak_mb']:.0f} MB "
              f"(+{rec['data_mb']:.0f})", flush=True)


if __name__ == "__main__":
    main()
