"""The h-ladder down to h = 0.01 (80,000 fluid particles) at dx/h = 0.5 (slow), with peak memory.

MVT / gaussian3, walls gp-asm and gp-u0m, Couette and Poiseuille from the steady profile to
nu t / B^2 = 0.1 (8,000 steps at h = 0.01). Also a script that prints the table::

    python tests/solver/ladder_fine.py [couette] [poiseuille]

Not collected by pytest (a script); tests/solver/test_ladder.py::test_fine_ladder_script_to_h_001
(slow) runs its cases and checks their orders.

Peak memory is the process's maximum resident set (``resource.getrusage``, which sees numba's
allocations too) and the peak of the Python/numpy allocations (``tracemalloc``) during each run.
"""
import resource
import sys
import time
import tracemalloc

from sphverify.scenes import SCENES
from sphverify import simulate

LADDER = (0.04, 0.02, 0.01)
TAU = 0.1
CASES = [(scene, wall) for scene in ("couette", "poiseuille") for wall in ("gp-asm", "gp-u0m")]


def run_case(scene, wall, h):
    """One run to nu t / B^2 = TAU; a dict of the result, the loop speed and the peak memory."""
    sc = SCENES.resolve(scene, "scene")
    tracemalloc.start()
    t0 = time.perf_counter()
    r = simulate(scene, wall, "mvt", h=h, t_end=TAU * sc.B**2 / sc.nu)
    total = time.perf_counter() - t0
    _, traced_peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    n = r.y.size * round(sc.L / r.dx)
    scale = 1.0 if scene == "couette" else getattr(sc, "U0", 1.0)
    return dict(scene=scene, wall=wall, h=h, particles=n, steps=r.steps, deviation=float(r.deviation[-1]),
                profile_error=float(r.profile_error_linf / scale), loop_seconds=r.wall_time,
                total_seconds=total, us_per_particle_step=r.wall_time / (r.steps * n) * 1e6,
                traced_peak_mb=traced_peak / 2**20,
                max_rss_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)


def _warm():
    """Compile the solver first, so that no run's loop time includes the JIT (the runs of 08:00 UTC
    on 13 Dec 2026 did not: their h = 0.04 rows include it)."""
    simulate("couette", "gp-asm", "mvt", h=0.1, t_end=0.01)


def main(scenes=("couette", "poiseuille")):
    head = ("scene", "wall", "h", "N", "steps", "deviation", "profile err", "loop s", "us/p-step",
            "traced MB", "maxRSS MB")
    _warm()
    print(("{:>10} " * len(head)).format(*head))
    for s, w in CASES:
        if s not in scenes:
            continue
        for h in LADDER:
            r = run_case(s, w, h)
            print(f"{s:>10} {w:>10} {h:>10g} {r['particles']:>10d} {r['steps']:>10d} {r['deviation']:>+10.3e} "
                  f"{r['profile_error']:>10.3e} {r['loop_seconds']:>10.1f} {r['us_per_particle_step']:>10.3f} "
                  f"{r['traced_peak_mb']:>10.1f} {r['max_rss_mb']:>10.0f}", flush=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:] or ("couette", "poiseuille")))
