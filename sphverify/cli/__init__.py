"""The ``sphverify`` command line: one module per sub-command, argparse and printing only.

Each sub-command module exposes ``add_parser(subparsers)``, which registers its
sub-parser with ``set_defaults(run=<function(args) -> int>)``; what a command
computes lives in the library (:mod:`sphverify.reports` and the functions it calls).
"""
from __future__ import annotations

import argparse
import sys
from importlib import import_module

from ..errors import InputError

__all__ = ["main", "build_parser", "COMMAND_NAMES"]

#: The sub-command names (each a module of this package), in the order ``sphverify --help`` lists them.
COMMAND_NAMES = ("laplacian", "reproduce", "simulate", "bench", "stress", "cases")


def __getattr__(name):
    # ``COMMANDS``, the sub-command modules: imported on first use, since they import the
    # library (numba, scipy, matplotlib) and one command needs only its own part of it
    if name == "COMMANDS":
        return tuple(import_module(f"{__name__}.{command}") for command in COMMAND_NAMES)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def build_parser(commands=COMMAND_NAMES) -> argparse.ArgumentParser:
    """The top-level parser with the sub-commands `commands` registered (default: all).

    Parameters
    ----------
    commands : sequence of str
        Names from :data:`COMMAND_NAMES`; only their modules are imported.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = argparse.ArgumentParser(
        prog="sphverify",
        description="Verification of SPH viscous terms and no-slip wall models "
                    "against manufactured solutions.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in commands:
        import_module(f"{__name__}.{command}").add_parser(sub)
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
    argv = sys.argv[1:] if argv is None else list(argv)
    # a command given: register (and import) only its module, the rest of the library stays unloaded
    asked = argv[:1] if argv[:1] and argv[0] in COMMAND_NAMES else COMMAND_NAMES
    args = build_parser(asked).parse_args(argv)
    try:
        return args.run(args)
    except InputError as exc:
        print(f"sphverify: error: {exc}", file=sys.stderr)
        return 2
