"""The ``sphverify simulate`` sub-command."""
from __future__ import annotations

import json

from ..kernels import KERNELS
from ..operators import OPERATORS
from ..scenes import SCENES
from ..walls import WALLS
from ..solver.simulate import STARTS, simulate
from ..solver.state import SOLVERS, TAKEDA_FORMS

__all__ = ["add_simulate_parser", "run_simulate"]


def add_simulate_parser(sub):
    """Add ``simulate`` to an argparse sub-parser set; ``args.run(args)`` then runs it."""
    p = sub.add_parser(
        "simulate",
        help="run the x-periodic channel (Couette or Poiseuille) with the discrete SPH solver",
        description="Run sphverify.simulate and print a summary: E_k against the exact "
                    "E0 (continuum and lattice sum), the operator's bulk bias, profile errors, "
                    "wall shear and E_k at fixed times nu t / B^2 in {0.1, 1, 3} when reached.")
    p.add_argument("scene", choices=SCENES.ids())
    p.add_argument("--wall", default="gp-asm", choices=[w for w in WALLS.ids() if w != "none"],
                   help="wall model (default: %(default)s)")
    p.add_argument("--operator", default="mvt", choices=OPERATORS.ids(),
                   help="viscous operator (default: %(default)s)")
    p.add_argument("--kernel", default="gaussian3", choices=KERNELS.ids(),
                   help="kernel (default: %(default)s)")
    p.add_argument("--h", type=float, default=0.05, help="smoothing length (default: %(default)s)")
    p.add_argument("--dx-over-h", type=float, default=0.5, help="dx / h (default: %(default)s)")
    p.add_argument("--start", default="steady", choices=STARTS, help="initial state (default: %(default)s)")
    p.add_argument("--t-end", type=float, default=None,
                   help="run to this time instead of the paper's stopping criterion")
    p.add_argument("--dt-factor", type=float, default=0.125, help="C in dt = C h^2/nu (default: %(default)s)")
    p.add_argument("--eta2", type=float, default=0.0, help="regularisation eta^2 (default: %(default)s)")
    p.add_argument("--allow-unstable", action="store_true", help="skip the stability check of --dt-factor")
    p.add_argument("--solver", default="auto", choices=SOLVERS,
                   help="every particle, one velocity per lattice row, or auto (default: %(default)s)")
    p.add_argument("--takeda", default="images", choices=TAKEDA_FORMS,
                   help="Takeda's wall term: image sum or boundary integral (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run_simulate)
    return p


def run_simulate(args) -> int:
    r = simulate(args.scene, args.wall, args.operator, kernel=args.kernel, h=args.h, dx_over_h=args.dx_over_h,
                 start=args.start, t_end=args.t_end, dt_factor=args.dt_factor, eta2=args.eta2,
                 allow_unstable=args.allow_unstable, solver=args.solver, takeda=args.takeda)
    nu_b2 = SCENES.resolve(args.scene).nu / SCENES.resolve(args.scene).B ** 2
    fixed = {tau: r.energy_at(tau / nu_b2) for tau in (0.1, 1.0, 3.0) if tau / nu_b2 <= r.times[-1]}
    if args.json:
        print(json.dumps({"scene": r.scene, "wall": r.wall, "operator": r.operator, "kernel": r.kernel,
                          "h": r.h, "dx": r.dx, "eta2": r.eta2, "solver": r.solver, "steps": r.steps, "t": float(r.times[-1]),
                          "stopped_by": r.stopped_by, "kinetic_energy": float(r.kinetic_energy[-1]),
                          "kinetic_energy_exact": r.kinetic_energy_exact,
                          "kinetic_energy_exact_lattice": r.kinetic_energy_exact_lattice,
                          "deviation": float(r.deviation[-1]), "bulk_bias": r.bulk_bias,
                          "energy_at_tau": {str(k): v for k, v in fixed.items()},
                          "profile_error_linf": r.profile_error_linf, "profile_error_l2": r.profile_error_l2,
                          "wall_shear": [float(s) for s in r.wall_shear],
                          "wall_shear_exact": list(r.wall_shear_exact), "wall_time": r.wall_time}))
        return 0
    print(r.summary())
    for tau, e in fixed.items():
        print(f"  E_k(nu t/B^2 = {tau:g}) = {e:.10g}  deviation {e / r.kinetic_energy_exact_lattice - 1:+.3e}"
              f"  (bulk bias {r.bulk_bias:+.3e})")
    return 0
