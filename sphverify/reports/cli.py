"""The ``sphverify`` command line."""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from ..errors import InputError
from ..fields import FIELDS
from ..kernels import KERNELS
from ..operators import OPERATORS, laplacian
from ..operators.continuous import METHODS
from ..walls import WALLS
from .tables import format_table

__all__ = ["main"]


def _laplacian_parser(sub):
    p = sub.add_parser(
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
    p.set_defaults(run=_run_laplacian)


def _run_laplacian(args) -> int:
    if args.points < 1:
        raise InputError(f"`--points` must be >= 1, got {args.points}")
    if not np.isfinite(args.y_max) or args.y_max < 0:
        raise InputError(f"`--y-max` must be finite and >= 0, got {args.y_max}")
    q = np.linspace(0.0, args.y_max, args.points)
    y = q * args.h
    value = laplacian(args.field, args.wall, args.operator, args.kernel, args.h, y,
                      args.Uw, method=args.method)
    exact = FIELDS.resolve(args.field).laplacian(y)
    if args.json:
        print(json.dumps({"field": args.field, "wall": args.wall, "operator": args.operator,
                          "kernel": args.kernel, "h": args.h, "Uw": args.Uw,
                          "y": y.tolist(), "value": value.tolist(), "exact": exact.tolist()}))
        return 0
    print(f"# {args.operator} / {args.wall} / {args.kernel}, field {args.field}, "
          f"h = {args.h:g}, Uw = {args.Uw:g}")
    print(format_table(["y/h", "computed", "exact", "error"],
                       zip(q, value, exact, value - exact), [".4f", ".10g", ".10g", ".3e"]))
    return 0


def _reproduce_parser(sub):
    from .cases import LEVELS

    p = sub.add_parser(
        "reproduce",
        help="redo the paper's study: figures, a verdict per claim, report.md and report.html",
        description="Recompute the paper's study (continuous SPH Laplacians near a wall; the "
                    "channel runs when the solver is available), decide every claim against "
                    "thresholds fixed in code, and write figures, report.md, a self-contained "
                    "report.html and the raw results (results/<hash>.json, results.json) into "
                    "DIR. Finished cases are cached: a rerun computes only what is missing.")
    p.add_argument("--level", default="quick", choices=list(LEVELS),
                   help="quick: h in {0.1, 0.05, 0.025}; full: the paper's ladder down to "
                        "h = 0.0125 (default: %(default)s)")
    p.add_argument("--out", default="sphverify-report", metavar="DIR",
                   help="report directory (default: %(default)s)")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="parallel worker processes (default: %(default)s)")
    p.add_argument("--force", action="store_true", help="recompute cases already cached")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the cases on this dask.distributed scheduler (needs sphverify[dask])")
    p.add_argument("--redraw", action="store_true",
                   help="compute nothing: redraw figures and report from the cached results")
    p.add_argument("--skip-solver", action="store_true",
                   help="leave out the solver layer: channel runs and the discrete-lattice "
                        "gap (their claims are reported as not run)")
    # undocumented: a custom h ladder, for tests and quick looks
    p.add_argument("--ladder", type=float, nargs="+", help=argparse.SUPPRESS)
    p.set_defaults(run=_run_reproduce)


def _run_reproduce(args) -> int:
    from .reproduce import reproduce

    try:
        result = reproduce(args.out, level=args.level, ladder=args.ladder, jobs=args.jobs,
                           force=args.force, scheduler=args.scheduler, redraw=args.redraw,
                           solver=False if args.skip_solver else None)
    except KeyboardInterrupt:
        from .store import ResultStore

        done = ResultStore(args.out).finished()
        print(f"sphverify: interrupted; {done} finished case(s) are kept in "
              f"{args.out}/results, rerun the same command to continue", file=sys.stderr)
        return 130
    rows = [(cid, o.status) for cid, o in result.outcomes.items()]
    width = max(len(r[0]) for r in rows)
    for cid, status in rows:
        print(f"{cid.ljust(width)}  {status}")
    run = result.run
    print(f"# cases: {len(run.computed)} computed, {len(run.cached)} cached, "
          f"{len(run.failed)} failed; report: {result.report_md}, {result.report_html}")
    for key, message in run.failed.items():
        print(f"sphverify: case {key} failed: {message}", file=sys.stderr)
    # a disagreeing claim is a finding, not an error; a failed case is an incomplete report
    return 1 if run.failed else 0


def _simulate_parser(sub):
    from .simulate_cli import add_simulate_parser

    add_simulate_parser(sub)


def _stress_parser(sub):
    from ..cli.stress import add_parser as add_stress_parser

    add_stress_parser(sub)


def _bench_parser(sub):
    p = sub.add_parser(
        "bench",
        help="work-precision diagrams from pytest-benchmark JSON",
        description="Turn the JSON of `pytest tests/benchmarks --benchmark-only "
                    "--benchmark-json=PATH` into a log-log diagram of wall time against error "
                    "(one curve per method, one panel per kernel) and a Markdown table.")
    p.add_argument("json", help="pytest-benchmark JSON file")
    p.add_argument("--out", default="sphverify-bench", help="output directory (default: %(default)s)")
    p.set_defaults(run=_run_bench)


def _run_bench(args) -> int:
    from .bench import work_precision

    png, md = work_precision(args.json, args.out)
    print(f"wrote {png} and {md}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sphverify",
        description="Verification of SPH viscous terms and no-slip wall models "
                    "against manufactured solutions.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    _laplacian_parser(sub)
    _reproduce_parser(sub)
    _simulate_parser(sub)
    _bench_parser(sub)
    _stress_parser(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except InputError as exc:
        print(f"sphverify: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
