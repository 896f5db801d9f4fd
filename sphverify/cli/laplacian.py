"""``sphverify laplacian``: the continuous SPH Laplacian on a profile of heights above a wall."""
from __future__ import annotations

import json

from ..fields import FIELDS
from ..kernels import KERNELS
from ..operators import OPERATORS
from ..operators.continuous import METHODS
from ..reports.summaries import laplacian_profile
from ..reports.tables import format_table
from ..walls import WALLS

__all__ = ["add_parser", "run"]


def add_parser(subparsers) -> None:
    """Register ``laplacian`` on `subparsers`; ``args.run(args)`` then runs it.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser(
        "laplacian",
        help="continuous SPH Laplacian of a manufactured field near a no-slip wall",
        description="Print y/h, the continuous SPH Laplacian, the exact f'' and the error "
                    "on a profile of heights above a wall at y = 0.")
    p.add_argument("--field", default="quadratic", choices=FIELDS.ids(),
                   help="manufactured field (default: %(default)s)")
    p.add_argument("--wall", default="gp-u0m", choices=WALLS.ids(),
                   help="wall model (default: %(default)s)")
    p.add_argument("--operator", default="mvt", choices=OPERATORS.ids(),
                   help="viscous operator (default: %(default)s)")
    p.add_argument("--kernel", default="gaussian", choices=KERNELS.ids(),
                   help="kernel (default: %(default)s)")
    p.add_argument("--h", type=float, default=0.05, help="smoothing length (default: %(default)s)")
    p.add_argument("--Uw", type=float, default=0.0, help="wall velocity (default: %(default)s)")
    p.add_argument("--y-max", type=float, default=4.0, metavar="Q",
                   help="largest y/h of the profile (default: %(default)s)")
    p.add_argument("--points", type=int, default=17, help="number of heights (default: %(default)s)")
    p.add_argument("--method", default="auto", choices=METHODS,
                   help="evaluation method (default: %(default)s)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(run=run)


def run(args) -> int:
    """Print the profile of `args` as a table (or JSON with ``--json``).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``laplacian``.

    Returns
    -------
    int
        0.
    """
    prof = laplacian_profile(args.field, args.wall, args.operator, args.kernel, args.h, Uw=args.Uw,
                             y_max=args.y_max, points=args.points, method=args.method)
    if args.json:
        print(json.dumps(prof.to_dict()))
        return 0
    print(f"# {args.operator} / {args.wall} / {args.kernel}, field {args.field}, "
          f"h = {args.h:g}, Uw = {args.Uw:g}")
    print(format_table(["y/h", "computed", "exact", "error"],
                       zip(prof.q, prof.value, prof.exact, prof.error), [".4f", ".10g", ".10g", ".3e"]))
    return 0
