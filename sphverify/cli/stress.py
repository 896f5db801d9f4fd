"""``sphverify stress``: placeholder that wires in the existing parser of ``reports.stress_cli``.

Helper "experiments" writes the real module (argparse and printing only); this one
exists so that ``sphverify stress`` keeps working on this branch until the merge.
"""
from __future__ import annotations

from ..reports.stress_cli import add_stress_parser

__all__ = ["add_parser"]


def add_parser(subparsers) -> None:
    """Register ``stress`` on `subparsers` (delegates to ``reports.stress_cli.add_stress_parser``).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    add_stress_parser(subparsers)
