"""``sphverify reproduce``: the paper's study redone as a report with a verdict per claim."""
from __future__ import annotations

import argparse
import sys

from ..reports.cases import DEFAULT_OUT, LEVELS
from ..reports.store import ResultStore

__all__ = ["add_parser", "run"]


def add_parser(subparsers) -> None:
    """Register ``reproduce`` on `subparsers`; ``args.run(args)`` then runs it.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser(
        "reproduce",
        help="redo the paper's study: figures, a verdict per claim, report.md and report.html",
        description="Recompute the paper's study (continuous SPH Laplacians near a wall, the "
                    "channel runs and the discrete-lattice gap), decide every claim against "
                    "thresholds fixed in code, and write figures, report.md, a self-contained "
                    "report.html and the raw results (results/<hash>.json, results.json) into "
                    "DIR. Finished cases are cached: a rerun computes only what is missing. "
                    "A case that fails is reported with its error and makes the exit status 1.")
    p.add_argument("--level", default="quick", choices=list(LEVELS),
                   help="quick: h in {0.1, 0.05, 0.025}; full: the paper's ladder down to "
                        "h = 0.0125 (default: %(default)s)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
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
    p.set_defaults(run=run)


def run(args) -> int:
    """Write the report of `args`, print one verdict per claim and the case counts.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``reproduce``.

    Returns
    -------
    int
        0 when every case ran (a disagreeing claim is a finding, not an error); 1 when a
        case failed (the report is written and names it); 130 when interrupted (the
        finished cases are kept).
    """
    from ..reports.reproduce import reproduce  # figures and solver: loaded only when it runs

    try:
        result = reproduce(args.out, level=args.level, ladder=args.ladder, jobs=args.jobs,
                           force=args.force, scheduler=args.scheduler, redraw=args.redraw,
                           solver=not args.skip_solver)
    except KeyboardInterrupt:
        done = ResultStore(args.out).finished()
        print(f"sphverify: interrupted; {done} finished case(s) are kept in "
              f"{args.out}/results, rerun the same command to continue", file=sys.stderr)
        return 130
    width = max(len(cid) for cid in result.outcomes)
    for cid, outcome in result.outcomes.items():
        print(f"{cid.ljust(width)}  {outcome.status}")
    run_ = result.run
    print(f"# cases: {len(run_.computed)} computed, {len(run_.cached)} cached, "
          f"{len(run_.failed)} failed; report: {result.report_md}, {result.report_html}")
    for key, message in run_.failed.items():
        print(f"sphverify: case {key} failed: {message}", file=sys.stderr)
    return 1 if run_.failed else 0
