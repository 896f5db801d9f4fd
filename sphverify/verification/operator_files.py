r"""The operator protocol through files, for codes that are not Python (C++, Fortran, ...).

:func:`export_cases` writes every case that :func:`~sphverify.verify_operator` with the
same options would run; the code computes :math:`(L u)_a` at every fluid particle of each
case and writes one result file per case; :func:`check_cases` (or
``verify_operator(results=DIR)``) reads the results back and builds the same report as a
Python operator returning the same numbers would get.

Layout of an export directory ``DIR`` (``<case>`` is ``<field>_h<h>``, h as Python's
``repr``, e.g. ``linear_h0.05``):

- ``manifest.json``: the format, the sphverify version, the options, the protocol in brief
  and, per case, its field, h, scalars, particle counts, file names and the result file
  it expects;
- ``<case>.npz``: ``fluid_x``, ``fluid_y``, ``fluid_u``, ``fluid_v``, ``fluid_volume``,
  ``fluid_mass``, ``fluid_rho``, the same with ``wall_``, ``probe`` (int64 indices into the
  fluid) and the scalars (``h``, ``dx``, ``radius``, ``Uw``, ``eta2``, ``rho0``,
  ``wall_plane`` (the wall plane y, ``case.wall_y``; not ``wall_y``, the wall particles' y),
  ``period`` (0 for an open strip), ``periodic``, ``margin``, ``kernel``,
  ``field``);
- ``<case>/fluid.csv``, ``<case>/wall.csv`` (header ``x,y,u,v,volume,mass,rho``),
  ``<case>/probe.csv`` (header ``fluid_index``), ``<case>/scalars.csv`` (header
  ``name,value``): the same numbers, written with 17 significant digits (they read back
  to the same doubles).

A result is ``<case>.txt`` (or ``.csv``: one number per line, in the order of the fluid
particles; blank lines and lines starting with ``#`` are skipped) or ``<case>.npy`` (a 1-D
array), in the results directory (the export directory itself, or another one).
"""
from __future__ import annotations

import inspect
import io
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .. import __version__
from .._io import atomic_write_bytes, atomic_write_text, check_writable
from .._validate import flag
from ..errors import InputError
from ..fields import FIELDS
from ..kernels import KERNELS
from ._inputs import ladder
from .operator_case import _build_case, strip_options
from .operator_check import OperatorError, OperatorReport, _checked, _fields, verify_operator

__all__ = ["export_cases", "check_cases", "read_results", "load_manifest", "results_operator", "case_name", "CasesExport",
           "MANIFEST", "FORMAT", "PROTOCOL", "RESULT_EXTENSIONS", "OPTIONS"]

#: The manifest's file name in an export directory.
MANIFEST = "manifest.json"
#: The manifest's format tag (a reader refuses any other).
FORMAT = "sphverify-cases/1"
#: The extensions of a result file, in the order they are looked for.
RESULT_EXTENSIONS = (".txt", ".csv", ".npy")
#: The options of a verification that the manifest records (those of ``verify_operator``).
OPTIONS = ("kernel", "dx_over_h", "h", "fields", "Uw", "eta2", "rho0", "periodic", "margin", "perturbation",
           "seed")
#: The protocol in brief, as the manifest states it.
PROTOCOL = ("For every case, return (L u)_a, the Laplacian of the x-velocity (not nu L u), at every fluid "
            "particle, in the order of fluid.csv (the fluid_* arrays of the .npz): write it as <case>.txt or "
            "<case>.csv (one value per line, 17 significant digits) or <case>.npy (a 1-D float64 array) in the "
            "results directory. Pairs count only when r < radius. Wall plane y = wall_plane; codes with wall "
            "particles assign their own ghost values from wall.csv, codes that mirror use the plane. period = 0: "
            "an open strip, else x-periodic with that period.")

_COLUMNS = ("x", "y", "u", "v", "volume", "mass", "rho")
#: Relative tolerance at which an exported array still equals the one this sphverify builds.
_SAME = 1e-13


def case_name(field: str, h: float) -> str:
    """The name ``<field>_h<h>`` of the case of field id `field` and smoothing length `h` (files, manifest).

    Parameters
    ----------
    field : str
        The field id.
    h : float
        The smoothing length (written as Python's ``repr`` of the float: it reads back exactly).
    """
    return f"{field}_h{float(h)!r}"


def _defaults() -> dict:
    """The defaults of :func:`verify_operator`'s options (one home: its signature)."""
    sig = inspect.signature(verify_operator).parameters
    return {k: sig[k].default for k in OPTIONS}


@dataclass(frozen=True)
class _Plan:
    """The checked options of a verification and the cases they make (names, fields, ladder)."""

    options: dict        # checked, JSON-able: ids, floats, lists
    given: dict          # the options as passed (Field and Kernel objects kept)
    hs: np.ndarray
    names: tuple
    objs: dict
    strip: object        # StripOptions

    def cases(self):
        """(name, i, case) for every field x h, in the order verify_operator calls them."""
        o = self.strip
        for name in self.names:
            for i, hi in enumerate(self.hs):
                yield name, i, _build_case(o.strip, self.objs[name], o.kernel, float(hi), o.dx_over_h * hi,
                                           o.radius_over_h * hi, o.Uw, o.eta2, o.rho0, o.margin, o.perturbation,
                                           o.seed)


def _plan(opts: dict, *, exportable: bool = False) -> _Plan:
    """Check the options of a verification (the same checks as verify_operator) and plan its cases."""
    if opts["kernel"] is None:
        raise TypeError("`kernel` is required (a KERNELS id or Kernel), unless a results directory with a "
                        "manifest.json gives it")
    hs = ladder("h", opts["h"])
    names, objs = _fields(opts["fields"])
    if not isinstance(opts["dx_over_h"], (str, bytes)) and np.ndim(opts["dx_over_h"]) != 0:
        raise InputError(f"`dx_over_h` must be one number for cases in files (a ladder of dx/h is verified in "
                         f"Python only), got {opts['dx_over_h']!r}")
    o = strip_options(kernel=opts["kernel"], dx_over_h=opts["dx_over_h"], Uw=opts["Uw"], eta2=opts["eta2"],
                      rho0=opts["rho0"], periodic=opts["periodic"], margin=opts["margin"],
                      perturbation=opts["perturbation"], seed=opts["seed"])
    if exportable:      # the manifest names ids: a check rebuilds the cases from them
        if o.kernel.id not in KERNELS.ids() or KERNELS.resolve(o.kernel.id) is not o.kernel:
            raise InputError(f"`kernel` must be a KERNELS id to export cases (the manifest names it), "
                             f"got {o.kernel!r}")
        for n in names:
            if n not in FIELDS.ids() or FIELDS.resolve(n) is not objs[n]:
                raise InputError(f"`fields` must be FIELDS ids to export cases (the manifest names them), "
                                 f"got {n!r}")
    options = {"kernel": o.kernel.id, "dx_over_h": o.dx_over_h, "h": [float(x) for x in hs], "fields": list(names),
               "Uw": o.Uw, "eta2": o.eta2, "rho0": o.rho0, "periodic": o.periodic, "margin": o.margin,
               "perturbation": o.perturbation, "seed": o.seed}
    return _Plan(options=options, given=dict(opts), hs=hs, names=names, objs=objs, strip=o)


# ----------------------------------------------------------------------------- export
@dataclass(frozen=True)
class CasesExport:
    """What :func:`export_cases` wrote.

    Attributes
    ----------
    directory : Path
        The export directory.
    manifest : dict
        The content of its ``manifest.json``.
    cases : tuple of str
        The case names, in the manifest's order.
    """

    directory: Path
    manifest: dict
    cases: tuple


def _csv(columns: dict, fmt: str = "%.17g") -> bytes:
    buf = io.StringIO()
    np.savetxt(buf, np.column_stack(list(columns.values())), fmt=fmt, delimiter=",", header=",".join(columns),
               comments="")
    return buf.getvalue().encode("utf-8")


def _scalars(case) -> dict:
    s = {"h": case.h, "dx": case.dx, "radius": case.radius, "Uw": case.Uw, "eta2": case.eta2, "rho0": case.rho0,
         "wall_plane": case.wall_y, "period": 0.0 if case.period is None else case.period, "margin": case.margin}
    return {k: float(v) for k, v in s.items()}


def _write_case(out: Path, name: str, case) -> dict:
    arrays = {f"{part}_{c}": getattr(getattr(case, part), c) for part in ("fluid", "wall") for c in _COLUMNS}
    scal = _scalars(case)
    buf = io.BytesIO()
    np.savez(buf, **arrays, probe=case.probe, **scal, periodic=case.period is not None, kernel=case.kernel.id,
             field=case.field.id)
    atomic_write_bytes(out / f"{name}.npz", buf.getvalue())
    sub = out / name
    sub.mkdir(exist_ok=True)
    files = {}
    for part in ("fluid", "wall"):
        p = getattr(case, part)
        atomic_write_bytes(sub / f"{part}.csv", _csv({c: getattr(p, c) for c in _COLUMNS}))
        files[part] = f"{name}/{part}.csv"
    atomic_write_bytes(sub / "probe.csv", _csv({"fluid_index": case.probe}, fmt="%d"))
    files["probe"] = f"{name}/probe.csv"
    atomic_write_text(sub / "scalars.csv", "name,value\n" + "".join(f"{k},{v!r}\n" for k, v in scal.items()))
    files["scalars"] = f"{name}/scalars.csv"
    return {"name": name, "field": case.field.id, "h": case.h, **{k: v for k, v in scal.items() if k != "h"},
            "n_fluid": len(case.fluid), "n_wall": len(case.wall), "n_probe": int(case.probe.size),
            "npz": f"{name}.npz", "csv": files, "result": f"{name}.txt",
            "result_alternatives": [f"{name}{e}" for e in RESULT_EXTENSIONS[1:]]}


def export_cases(out, *, kernel, dx_over_h=0.5, h=(0.1, 0.05, 0.025), fields=("linear", "quadratic", "sine"),
                 Uw=0.0, eta2=0.0, rho0=1.0, periodic=False, margin=2.0, perturbation=0.0, seed=0,
                 force=False) -> CasesExport:
    """Write every case of the verification ``verify_operator(..., same options)`` runs, for a code to read.

    Every option is checked before anything is written (the messages name it).

    Parameters
    ----------
    out : str or PathLike
        The export directory; created if missing; refused if not empty unless `force`.
    kernel : str
        A ``KERNELS`` id (the manifest names it).
    dx_over_h : float
        Particle spacing over h, in (0, 1].
    h : sequence of float
        The ladder of smoothing lengths (>= 2, > 0, strictly monotone).
    fields : sequence of str
        ``FIELDS`` ids, distinct.
    Uw : float
        Wall velocity.
    eta2 : float
        Pair regularisation in units of h^2, >= 0.
    rho0 : float
        Density, > 0.
    periodic : bool
        x-periodic strips.
    margin : float
        Reach of the strip beyond the probes, in interaction radii, >= 1.
    perturbation : float
        Disorder ε in [0, 1] of the fluid positions (``verify_operator``'s).
    seed : int
        Seed of the displacements, >= 0.
    force : bool
        Write into a non-empty directory, replacing files of the same names (other files,
        results of an earlier export among them, are left alone).

    Returns
    -------
    CasesExport

    Raises
    ------
    InputError
        A bad option (named), a non-empty `out` without `force`, or an unwritable `out`.
    """
    plan = _plan(dict(kernel=kernel, dx_over_h=dx_over_h, h=h, fields=fields, Uw=Uw, eta2=eta2, rho0=rho0,
                      periodic=periodic, margin=margin, perturbation=perturbation, seed=seed), exportable=True)
    force = flag("force", force)
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"`out` {str(out)!r} is not a directory")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise InputError(f"`out` {str(out)!r} is not empty; choose an empty directory or pass `force=True` "
                         f"(`--force`)")
    check_writable(out, "")
    cases = [_write_case(out, case_name(name, case.h), case) for name, _, case in plan.cases()]
    manifest = {"format": FORMAT, "sphverify": __version__, "protocol": PROTOCOL, "options": plan.options,
                "columns": list(_COLUMNS), "result_extensions": list(RESULT_EXTENSIONS), "cases": cases}
    atomic_write_text(out / MANIFEST, json.dumps(manifest, indent=1) + "\n")
    return CasesExport(directory=out, manifest=manifest, cases=tuple(c["name"] for c in cases))


# ----------------------------------------------------------------------------- read back
def load_manifest(directory) -> dict:
    """The manifest of export directory `directory` (format checked).

    Parameters
    ----------
    directory : str or PathLike
        An export directory.

    Raises
    ------
    InputError
        No readable ``manifest.json`` there, or not one of this format.
    """
    path = Path(directory) / MANIFEST
    try:
        m = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"no {MANIFEST} in {str(directory)!r}: not a directory written by "
                         f"`sphverify cases export`") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{str(path)!r} cannot be read as JSON: {exc}") from None
    if not isinstance(m, dict) or m.get("format") != FORMAT or not isinstance(m.get("options"), dict):
        raise InputError(f"{str(path)!r} is not a manifest of format {FORMAT!r}")
    missing = [k for k in OPTIONS if k not in m["options"]]
    if missing:
        raise InputError(f"{str(path)!r} lacks the options {', '.join(missing)}")
    return m


def _same_option(key, given, recorded) -> bool:
    if key == "kernel":
        return (given if isinstance(given, str) else getattr(given, "id", None)) == recorded
    if key == "fields":
        given = (given,) if isinstance(given, str) else given
        return [g if isinstance(g, str) else getattr(g, "id", None) for g in given] == list(recorded)
    if key == "h":
        try:
            g = np.atleast_1d(np.asarray(given, dtype=float))
        except (TypeError, ValueError):
            return False
        r = np.asarray(recorded, dtype=float)
        return g.shape == r.shape and bool(np.all(np.abs(g - r) <= 1e-12 * np.abs(r)))
    return given == recorded


def _merge(recorded: dict, given: dict, source: str) -> dict:
    """The manifest's options; a given option that is not the default and differs from them is refused."""
    defaults = _defaults()
    recorded = {**{k: defaults[k] for k in OPTIONS if k != "kernel"}, **recorded}   # older manifests: no seed
    for k in OPTIONS:
        g = given[k]
        if g is None and k == "kernel":
            continue
        if _same_option(k, g, recorded[k]) or (k != "kernel" and _same_option(k, g, defaults[k])):
            continue
        raise InputError(f"`{k}` = {g!r} differs from {recorded[k]!r} in {source}: the results were computed on "
                         f"the cases of that manifest (leave `{k}` out, or export the cases again)")
    return dict(recorded)


def _check_exported(plan: _Plan, manifest: dict, directory: Path) -> None:
    """The cases in `directory` are those this sphverify builds from the manifest's options."""
    listed = {c.get("name"): c for c in manifest.get("cases", []) if isinstance(c, dict)}
    for name, _, case in plan.cases():
        cname = case_name(name, case.h)
        entry = listed.get(cname)
        where = f"case {cname} of {str(directory / MANIFEST)!r}"
        if entry is None:
            raise InputError(f"{where} is missing: the manifest does not list every case of its options")
        if (entry.get("n_fluid"), entry.get("n_wall"), entry.get("n_probe")) != (len(case.fluid), len(case.wall),
                                                                                case.probe.size):
            raise InputError(f"{where}: the exported particle counts differ from the cases sphverify {__version__} "
                             f"builds from these options; export the cases again")
        npz = directory / entry.get("npz", f"{cname}.npz")
        if not npz.is_file():
            continue        # the CSV-only copy of an export: the counts above are the check
        with np.load(npz, allow_pickle=False) as z:
            for part in ("fluid", "wall"):
                for c in _COLUMNS:
                    a, b = z[f"{part}_{c}"], getattr(getattr(case, part), c)
                    scale = float(np.max(np.abs(b))) if b.size else 0.0
                    if a.shape != b.shape or not np.all(np.abs(a - b) <= _SAME * scale):
                        raise InputError(f"{where}: {part}_{c} in {str(npz)!r} differs from the case sphverify "
                                         f"{__version__} builds from these options; export the cases again")


def _result_file(directory: Path, cname: str, where: str) -> Path:
    found = [directory / f"{cname}{e}" for e in RESULT_EXTENSIONS if (directory / f"{cname}{e}").is_file()]
    if not found:
        raise InputError(f"missing result of {where}: no {cname}.txt, {cname}.csv or {cname}.npy in "
                         f"{str(directory)!r}")
    if len(found) > 1:
        raise InputError(f"{where} has several result files in {str(directory)!r} "
                         f"({', '.join(p.name for p in found)}): keep one")
    return found[0]


def _read_text(path: Path, where: str) -> np.ndarray:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"result file {str(path)!r} ({where}) cannot be read: {exc}") from None
    values = []
    for number, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        try:
            values.append(float(s))
        except ValueError:
            raise InputError(f"result file {str(path)!r} ({where}), line {number}: {s[:40]!r} is not a number "
                             f"(one value per line)") from None
    return np.array(values, dtype=float)


def _read_npy(path: Path, where: str) -> np.ndarray:
    try:
        a = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise InputError(f"result file {str(path)!r} ({where}) is not a readable .npy array: {exc}") from None
    if not isinstance(a, np.ndarray) or a.dtype.kind not in "fiu":
        raise InputError(f"result file {str(path)!r} ({where}) holds {getattr(a, 'dtype', type(a))}, expected "
                         f"real numbers")
    return a


def _values(a, case, subject: str) -> np.ndarray:
    """`a` (array_like) as the checked (L u) of `case` (``operator_check._checked``; messages start with `subject`)."""
    try:
        a = np.asarray(a)
    except (TypeError, ValueError):
        raise OperatorError(f"{subject} {type(a).__name__}, not an array of numbers") from None
    return _checked(a, case, subject, "")


def read_results(directory, *, cases=None, **options) -> dict:
    """The results a code wrote into `directory`, as ``{(field, h): ndarray}``, every one checked.

    Parameters
    ----------
    directory : str or PathLike
        The results directory: one file per case (``<case>.txt``, ``.csv`` or ``.npy``).
    cases : str or PathLike, optional
        The export directory whose manifest gives the options (and whose exported cases are
        checked against what this sphverify builds); default: `directory` if it holds a
        manifest, else the options must be given.
    **options
        The options of :func:`verify_operator` (``kernel``, ``h``, ...): with a manifest, any
        that is given, not its default and differs from the manifest's is refused.

    Returns
    -------
    dict
        ``{(field, h): float64 array of one value per fluid particle}``.

    Raises
    ------
    InputError
        A missing, unreadable, non-numeric, wrong-length or non-finite result (naming the file
        and the case), a mismatched option, or exported cases that differ from today's.
    """
    return _from_directory(Path(directory), None if cases is None else Path(cases), options)[1]


def _given(options: dict) -> dict:
    unknown = sorted(set(options) - set(OPTIONS))
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(unknown)}; valid: {', '.join(OPTIONS)}")
    return {**_defaults(), **options}


def _from_directory(directory: Path, cases: Path | None, options: dict):
    given = _given(options)
    if not directory.is_dir():
        raise InputError(f"`results` {str(directory)!r} is not a directory")
    if cases is None and (directory / MANIFEST).is_file():
        cases = directory
    if cases is not None:
        manifest = load_manifest(cases)
        opts = _merge(manifest["options"], given, repr(str(cases / MANIFEST)))
        plan = _plan(opts)
        _check_exported(plan, manifest, cases)
    else:
        plan = _plan(given)
    out = {}
    for name, i, case in plan.cases():
        cname = case_name(name, case.h)
        where = f"case {cname} (field {name!r}, h = {case.h!r})"
        path = _result_file(directory, cname, where)
        a = _read_npy(path, where) if path.suffix == ".npy" else _read_text(path, where)
        out[(name, float(plan.hs[i]))] = _values(a, case, f"result file {str(path)!r} ({where}) holds")
    return plan, out


class _Answers:
    """A protocol operator that returns a code's stored results: ``answers(case)`` -> the array of its case."""

    def __init__(self, table: dict, name: str):
        self._table = table           # (field id, h) -> read-only float64 array
        self.__qualname__ = name      # the report's name (verify_operator reads __qualname__)

    def __call__(self, case):
        for (f, h), a in self._table.items():
            if f == case.field.id and abs(h - case.h) <= 1e-12 * case.h:
                return a.copy()
        raise KeyError((case.field.id, case.h))     # unreachable: results_operator checked every case


def results_operator(results, **options):
    """The stored results `results` as a protocol operator, and the options to verify them with.

    What ``verify_operator(results=...)`` calls.

    Parameters
    ----------
    results : str, PathLike or Mapping
        A results directory (see :func:`read_results`; with a manifest, its options are used),
        or a mapping ``{(field, h): array_like}`` with one entry per case (h matched within
        1e-12 relative; field an id or a Field).
    **options
        The options of :func:`verify_operator` (all of :data:`OPTIONS`).

    Returns
    -------
    (callable, dict)
        The operator and the options (a manifest's where there is one).

    Raises
    ------
    InputError, OperatorError, TypeError
        Naming the file or key and the case: see :func:`read_results`; for a mapping a missing
        case, a key that is no case, or a value that is not one finite number per fluid particle.
    """
    if isinstance(results, (str, os.PathLike)):
        plan, table = _from_directory(Path(results), None, options)
        name = f"results in {str(results)}"
    elif isinstance(results, Mapping):
        plan = _plan(_given(options))
        table, seen = {}, set()
        cases = {(name, i): case for name, i, case in plan.cases()}
        for key, value in results.items():
            if not (isinstance(key, tuple) and len(key) == 2):
                raise InputError(f"`results` keys must be (field, h) pairs, got {key!r}")
            f = key[0] if isinstance(key[0], str) else getattr(key[0], "id", None)
            hk = float(key[1]) if isinstance(key[1], (int, float, np.floating)) else math.nan
            match = [i for i, hi in enumerate(plan.hs) if abs(hi - hk) <= 1e-12 * hi]
            if f not in plan.names or not match:
                raise InputError(f"`results` key {key!r} is no case of this verification (fields "
                                 f"{', '.join(plan.names)}; h {', '.join(repr(float(x)) for x in plan.hs)})")
            k = (f, match[0])
            if k in seen:
                raise InputError(f"`results` has two entries for field {f!r}, h = {plan.hs[match[0]]!r}")
            seen.add(k)
            case = cases[k]
            table[(f, float(plan.hs[match[0]]))] = _values(value, case,
                                                           f"`results`[{key!r}] (field {f!r}, h = {case.h!r}) holds")
        missing = [k for k in cases if k not in seen]
        if missing:
            f, i = missing[0]
            raise InputError(f"`results` has no entry for field {f!r}, h = {float(plan.hs[i])!r} ({len(missing)} "
                             f"cases missing)")
        name = "results"
    else:
        raise TypeError(f"`results` must be a directory or a mapping {{(field, h): array}}, "
                        f"got {type(results).__name__}")
    for a in table.values():
        a.setflags(write=False)
    return _Answers(table, name), plan.given


def check_cases(cases, results=None) -> OperatorReport:
    """The report of a code's results on the cases of an export directory (``sphverify cases check``).

    Parameters
    ----------
    cases : str or PathLike
        The export directory (its manifest gives the options).
    results : str or PathLike, optional
        The directory of the result files; default `cases`.

    Returns
    -------
    OperatorReport
        The report ``verify_operator`` gives a Python operator returning the same numbers
        (its ``name`` says where the results came from).

    Raises
    ------
    InputError
        See :func:`read_results`.
    """
    cases = Path(cases)
    if not cases.is_dir():
        raise InputError(f"`cases` {str(cases)!r} is not a directory")
    results = cases if results is None else Path(results)
    plan, table = _from_directory(results, cases, {})
    report = verify_operator(results=table, **{k: plan.options[k] for k in OPTIONS})
    return replace(report, name=f"results in {str(results)}")
