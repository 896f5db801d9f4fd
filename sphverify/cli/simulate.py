"""``sphverify simulate``: one run of the x-periodic channel and a summary of it."""
from __future__ import annotations

import json

from ..kernels import KERNELS
from ..operators import OPERATORS
from ..reports.summaries import simulation_summary
from ..scenes import SCENES
from ..solver.simulate import STARTS, simulate
from ..solver.state import SOLVERS, TAKEDA_FORMS
from ..walls import WALLS, is_discrete

__all__ = ["add_parser", "run"]


def add_parser(subparsers):
    """Register ``simulate`` on `subparsers`; ``args.run(args)`` then runs it.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.

    Returns
    -------
    argparse.ArgumentParser
        The ``simulate`` sub-parser.
    """
    p = subparsers.add_parser(
        "simulate",
        help="run the x-periodic channel (Couette or Poiseuille) with the discrete SPH solver",
        description="Run sphverify.simulate and print a summary: E_k against the exact "
                    "E0 (continuum and lattice sum), the operator's bulk bias, profile errors, "
                    "wall shear and E_k at fixed times nu t / B^2 in {0.1, 1, 3} when reached.")
    p.add_argument("scene", choices=SCENES.ids())
    p.add_argument("--wall", default="gp-asm", choices=WALLS.ids(where=is_discrete),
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
    p.add_argument("--eta2", type=float, default=0.0, help="pair regularisation r^2/(r^2 + eta2 h^2), in units of h^2 "
                   "(Morris 1997, PySPH eta=0.01: 0.01; default: %(default)s)")
    p.add_argument("--allow-unstable", action="store_true", help="skip the stability check of --dt-factor")
    p.add_argument("--solver", default="auto", choices=SOLVERS,
                   help="every particle, one velocity per lattice row, or auto (default: %(default)s)")
    p.add_argument("--takeda", default="images", choices=TAKEDA_FORMS,
                   help="Takeda's wall term: image sum or boundary integral (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(run=run)
    return p


def run(args) -> int:
    """Run the channel of `args` and print its summary (or JSON with ``--json``).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``simulate``.

    Returns
    -------
    int
        0.
    """
    r = simulate(args.scene, args.wall, args.operator, kernel=args.kernel, h=args.h,
                 dx_over_h=args.dx_over_h, start=args.start, t_end=args.t_end,
                 dt_factor=args.dt_factor, eta2=args.eta2, allow_unstable=args.allow_unstable,
                 solver=args.solver, takeda=args.takeda)
    summary = simulation_summary(r)
    if args.json:
        print(json.dumps(summary.to_dict()))
        return 0
    print(r.summary())
    for tau, e in summary.energy_at_tau.items():
        print(f"  E_k(nu t/B^2 = {tau:g}) = {e:.10g}  deviation {e / r.kinetic_energy_exact_lattice - 1:+.3e}"
              f"  (bulk bias {r.bulk_bias:+.3e})")
    return 0
