"""The ``sphverify`` command line: one module per sub-command, argparse and printing only.

Each sub-command module exposes ``add_parser(subparsers)``, which registers its
sub-parser with ``set_defaults(run=<function(args) -> int>)``; what a command
computes lives in the library (:mod:`sphverify.reports` and the functions it calls).
"""
from __future__ import annotations

import argparse
import sys

from ..errors import InputError
from . import bench, cases, laplacian, reproduce, simulate, stress

__all__ = ["main", "build_parser"]

#: The sub-command modules, in the order ``sphverify --help`` lists them.
COMMANDS = (laplacian, reproduce, simulate, bench, stress, cases)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every sub-command of :data:`COMMANDS` registered.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = argparse.ArgumentParser(
        prog="sphverify",
        description="Verification of SPH viscous terms and no-slip wall models "
                    "against manufactured solutions.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def main(argv=None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit status: 0 on success, 2 for bad input (an :class:`~sphverify.InputError`,
        printed as ``sphverify: error: ...``), or what the sub-command returns.
        argparse itself exits with 2 (``SystemExit``) for an unknown option or choice.
    """
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except InputError as exc:
        print(f"sphverify: error: {exc}", file=sys.stderr)
        return 2
