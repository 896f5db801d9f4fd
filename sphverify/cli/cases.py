"""``sphverify cases``: the operator protocol through files, for codes that are not Python.

``cases export`` writes every case of a verification (``.npz``, CSV, ``manifest.json``);
the code writes one result file per case; ``cases check`` reads them back and prints the
report ``sphverify.verify_operator`` gives (see ``sphverify.verification.operator_files``).
"""
from __future__ import annotations

import inspect

from ..errors import InputError
from ..fields import FIELDS
from ..kernels import KERNELS
from ..verification.operator_check import (REFERENCE_OPERATORS, REFERENCE_WALLS, OperatorAssertionError,
                                           verify_operator)
from ..verification.operator_files import MANIFEST, PROTOCOL, check_cases, export_cases

__all__ = ["add_parser", "run_export", "run_check"]

#: verify_operator's defaults, shown by ``--help`` (one home: its signature).
_DEFAULTS = {k: p.default for k, p in inspect.signature(verify_operator).parameters.items()}


def add_parser(subparsers) -> None:
    """Register ``cases`` (``cases export``, ``cases check``) on `subparsers`.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers`` returned.
    """
    p = subparsers.add_parser(
        "cases",
        help="export the verification's cases to files, check a code's results read back from files",
        description="The operator protocol through files, for codes that are not Python (C++, Fortran): "
                    "`cases export` writes every case of a verification, `cases check` reads the code's "
                    "results and prints the report sphverify.verify_operator gives.")
    sub = p.add_subparsers(dest="cases_command", metavar="ACTION", required=True)

    e = sub.add_parser("export", help="write every case of a verification (.npz, CSV, manifest.json)",
                       description="Write every case that verify_operator with these options runs: one "
                                   f"<field>_h<h>.npz per case, the same as CSV in <field>_h<h>/, and {MANIFEST}. "
                                   f"Protocol: {PROTOCOL}")
    e.add_argument("--kernel", required=True, choices=KERNELS.ids(), help="the kernel your code uses")
    e.add_argument("--dx-over-h", type=float, default=_DEFAULTS["dx_over_h"],
                   help="particle spacing over h, in (0, 1] (default: %(default)s)")
    e.add_argument("--h", type=float, nargs="+", default=list(_DEFAULTS["h"]), metavar="H",
                   help="the ladder of smoothing lengths (default: %(default)s)")
    e.add_argument("--fields", nargs="+", default=list(_DEFAULTS["fields"]), choices=FIELDS.ids(), metavar="FIELD",
                   help=f"manufactured fields, of {', '.join(FIELDS.ids())} (default: %(default)s)")
    e.add_argument("--Uw", type=float, default=_DEFAULTS["Uw"], help="wall velocity (default: %(default)s)")
    e.add_argument("--eta2", type=float, default=_DEFAULTS["eta2"],
                   help="your pair regularisation r^2/(r^2 + eta2 h^2), in units of h^2 (default: %(default)s)")
    e.add_argument("--rho0", type=float, default=_DEFAULTS["rho0"], help="density (default: %(default)s)")
    e.add_argument("--periodic", action="store_true", help="x-periodic strips instead of open ones")
    e.add_argument("--margin", type=float, default=_DEFAULTS["margin"],
                   help="reach of the strip beyond the probes, in interaction radii (default: %(default)s)")
    e.add_argument("--perturbation", type=float, default=_DEFAULTS["perturbation"],
                   help="disorder of the fluid positions, in [0, 1]: displacements uniform in "
                        "[-eps dx/2, eps dx/2]^2 (default: %(default)s)")
    e.add_argument("--seed", type=int, default=_DEFAULTS["seed"],
                   help="seed of the displacements (default: %(default)s)")
    e.add_argument("--out", required=True, metavar="DIR", help="the export directory (empty, or use --force)")
    e.add_argument("--force", action="store_true",
                   help="write into a non-empty DIR, replacing files of the same names")
    e.set_defaults(run=run_export)

    c = sub.add_parser("check", help="read a code's results and print the report",
                       description="Read the results of the cases exported to DIR (one <field>_h<h>.txt, .csv or "
                                   ".npy per case, in RESULTS) and print the report verify_operator gives; the "
                                   f"options are those of DIR/{MANIFEST}.")
    c.add_argument("cases", metavar="DIR", help="the export directory (holds manifest.json)")
    c.add_argument("results", metavar="RESULTS", nargs="?", default=None,
                   help="the directory of the result files (default: DIR)")
    c.add_argument("--format", default="text", choices=("text", "markdown", "json"),
                   help="how to print the report (default: %(default)s)")
    c.add_argument("--behaves-like", default=None, choices=REFERENCE_WALLS, metavar="WALL",
                   help=f"exit with 1 unless the results behave like this built-in wall "
                        f"({', '.join(REFERENCE_WALLS)})")
    c.add_argument("--operator", default=None, choices=REFERENCE_OPERATORS,
                   help="with --behaves-like: the fluid operator too")
    c.set_defaults(run=run_check)


def run_export(args) -> int:
    """Write the cases of `args` and print what was written and what the code must return.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``cases export``.

    Returns
    -------
    int
        0.
    """
    ex = export_cases(args.out, kernel=args.kernel, dx_over_h=args.dx_over_h, h=args.h, fields=args.fields,
                      Uw=args.Uw, eta2=args.eta2, rho0=args.rho0, periodic=args.periodic, margin=args.margin,
                      perturbation=args.perturbation, seed=args.seed, force=args.force)
    first = ex.manifest["cases"][0]
    print(f"wrote {len(ex.cases)} cases to {ex.directory} ({MANIFEST}; per case <case>.npz and "
          f"<case>/fluid.csv, wall.csv, probe.csv, scalars.csv; {first['n_fluid']} fluid and "
          f"{first['n_wall']} wall particles each):")
    for entry in ex.manifest["cases"]:
        print(f"  {entry['name']:<22} field {entry['field']:<10} h = {entry['h']!r:<8} -> result {entry['result']}")
    print(f"protocol: {PROTOCOL}")
    print(f"then: sphverify cases check {ex.directory} RESULTS")
    return 0


def run_check(args) -> int:
    """Print the report of the results of `args`; with ``--behaves-like``, gate on it.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``cases check``.

    Returns
    -------
    int
        0, or 1 when the ``--behaves-like`` gate fails (its table printed).
    """
    if args.operator is not None and args.behaves_like is None:
        raise InputError("`--operator` needs `--behaves-like`")
    report = check_cases(args.cases, args.results)
    print({"text": str, "markdown": lambda r: r.to_markdown(), "json": lambda r: r.to_json()}[args.format](report))
    if args.behaves_like is None:
        return 0
    try:
        report.assert_behaves_like(args.behaves_like, operator=args.operator)
    except OperatorAssertionError as exc:
        print(f"\n{exc}")
        return 1
    return 0
