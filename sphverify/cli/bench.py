"""``sphverify bench``: work-precision diagrams from pytest-benchmark JSON."""
from __future__ import annotations

from ..reports.bench import work_precision

__all__ = ["add_parser", "run"]


def add_parser(subparsers) -> None:
    """Register ``bench`` on `subparsers`; ``args.run(args)`` then runs it.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser(
        "bench",
        help="work-precision diagrams from pytest-benchmark JSON",
        description="Turn the JSON of `pytest tests/benchmarks --benchmark-only "
                    "--benchmark-json=PATH` into a log-log diagram of wall time against error "
                    "(one curve per method, one panel per kernel) and a Markdown table.")
    p.add_argument("json", help="pytest-benchmark JSON file")
    p.add_argument("--out", default="sphverify-bench", help="output directory (default: %(default)s)")
    p.set_defaults(run=run)


def run(args) -> int:
    """Write the diagram and the table of `args` and print their paths.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``bench``.

    Returns
    -------
    int
        0.
    """
    png, md = work_precision(args.json, args.out)
    print(f"wrote {png} and {md}")
    return 0
