"""``sphverify reproduce``: the paper's study redone as a report with a verdict per claim.

Orchestration only: build the cases of a :class:`~sphverify.reports.cases.Plan`,
run the missing ones (:mod:`.runner`, cached per case by :mod:`.store`), decide
the claims (:mod:`.claims`, :mod:`.solver_cases`), draw the figures
(:mod:`.figures`) and write ``report.md``, ``report.html`` and ``results.json``.
"""
from __future__ import annotations

import json
import math
import platform
import time
from dataclasses import dataclass
from pathlib import Path

import sphverify

from ..errors import InputError
from . import figures as _fig
from .cases import LEVELS, Plan
from .claims import AGREES, DISAGREES, NOT_RUN, NotRun, Outcome, evaluate
from .document import ClaimRow, FigureEntry, ReportData, TimingRow
from .html import render_html
from .markdown import render_markdown
from .runner import RunSummary, run_cases
from .._io import atomic_write_text, check_writable
from .store import ResultStore
from .studies import STUDIES

__all__ = ["reproduce", "Reproduction", "DEFAULT_OUT", "CLAIMS"]

DEFAULT_OUT = "sphverify-report"
#: Every claim of the report, in the order of the paper.
CLAIMS = tuple(c for s in STUDIES for c in s.claims)


@dataclass(frozen=True)
class Reproduction:
    """What :func:`reproduce` produced.

    Attributes
    ----------
    out : Path
        The report directory.
    outcomes : dict
        Claim id -> :class:`~sphverify.reports.claims.Outcome`.
    run : RunSummary
        Computed, cached and failed cases.
    figures : list of Path
    report_md, report_html, index : Path
    """

    out: Path
    outcomes: dict
    run: RunSummary
    figures: list
    report_md: Path
    report_html: Path
    index: Path


def _plan(level, ladder) -> Plan:
    if level not in LEVELS:
        raise InputError(f"unknown level {level!r} for `--level`; valid: {', '.join(LEVELS)}")
    base = LEVELS[level]
    if ladder is None:
        return base
    try:
        hs = tuple(sorted({float(h) for h in ladder}, reverse=True))
    except (TypeError, ValueError):
        raise InputError(f"`ladder` must be a sequence of numbers, got {ladder!r}") from None
    if len(hs) < 2 or not all(math.isfinite(h) and h > 0 for h in hs):
        raise InputError(f"`ladder` needs at least two distinct finite h > 0, got {ladder!r}")
    return Plan(level, hs, base.points)


def _versions() -> dict:
    import matplotlib
    import numba
    import numpy
    import scipy

    return {"python": platform.python_version(), "numpy": numpy.__version__,
            "scipy": scipy.__version__, "numba": numba.__version__,
            "matplotlib": matplotlib.__version__, "sphverify": sphverify.__version__}


def _records_from_store(cases, store) -> RunSummary:
    summary = RunSummary()
    for case in cases:
        record = store.load(case)
        if record is not None:
            summary.records[case.key] = record
            summary.cached.append(case.key)
    missing = len(set(c.key for c in cases)) - len(summary.records)
    if missing:
        raise InputError(f"`--redraw`: {missing} of the cases have no stored result in "
                         f"{str(store.dir)!r}; run without --redraw first")
    return summary


def reproduce(out=DEFAULT_OUT, *, level="quick", ladder=None, jobs=1, force=False, scheduler=None,
              redraw=False, solver=None, progress=None) -> Reproduction:
    """Recompute the paper's study and write the report into `out`.

    Parameters
    ----------
    out : path-like
        Report directory (created); results are cached in ``out/results``.
    level : {"quick", "full"}
        quick: h in {0.1, 0.05, 0.025}; full: down to 0.0125 (continuous study).
    ladder : sequence of float, optional
        Replace the level's h ladder (at least two values; for tests and quick looks).
    jobs : int
        Parallel worker processes (1: in this process).
    force : bool
        Recompute cases already in the cache.
    scheduler : str or distributed.Client, optional
        Run the cases on this dask.distributed scheduler.
    redraw : bool
        Compute nothing: redraw figures and report from the stored results.
    solver : bool, optional
        Run the solver layer (channel runs and the discrete-lattice gap); default: if
        it is available.
    progress : bool, optional
        Progress bars; default: only when stdout is a terminal.

    Returns
    -------
    Reproduction

    Raises
    ------
    InputError
        Unknown level, bad ladder or jobs, an output directory that cannot be
        written (checked before any computation), dask missing for `scheduler`,
        or `redraw` without stored results.
    KeyboardInterrupt
        Passed on; every case finished before it is on disk.
    """
    t0 = time.perf_counter()
    plan = _plan(level, ladder)
    if not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"`--jobs` must be an integer >= 1, got {jobs!r}")
    out = check_writable(out)
    store = ResultStore(out)

    # which studies run: available ones, unless switched off (solver=False)
    skipped = {}
    for study in STUDIES:
        if not study.available():
            skipped[study.id] = study.unavailable
        elif study.solver_layer and solver is False:
            skipped[study.id] = "solver skipped"
    running = [s for s in STUDIES if s.id not in skipped]
    all_cases = list(dict.fromkeys(c for s in running for c in s.cases(plan)))
    if redraw:
        run = _records_from_store(all_cases, store)
    else:
        run = run_cases(all_cases, store, jobs=jobs, scheduler=scheduler, force=force,
                        progress=progress, desc=f"sphverify reproduce ({level})")

    def get(case):
        record = run.records.get(case.key)
        if record is None:
            reason = run.failed.get(case.key)
            raise NotRun(f"case failed: {reason}" if reason else f"no result for {case.label()}")
        return record["result"]

    outcomes = {}
    for study in STUDIES:
        for claim in study.claims:
            outcomes[claim.id] = (Outcome(NOT_RUN, f"not run ({skipped[study.id]})")
                                  if study.id in skipped else evaluate(claim, get, plan))

    fig_dir = out / "figures"
    fig_dir.mkdir(exist_ok=True)
    entries = []
    for study in running:
        for spec in study.figures:
            try:
                caption = spec.draw(get, plan, fig_dir / spec.file)
            except NotRun:  # its cases are missing: the claims table already says why
                continue
            entries.append(FigureEntry(f"figures/{spec.file}", spec.title, caption))
    if "solver" not in skipped:               # the Stability section: eigenvalue bounds, no runs
        from .stress import reproduce_stability_entry

        entries.append(FigureEntry(*reproduce_stability_entry(out, fig_dir)))

    settings = {"level": plan.level, "h ladder (continuous)": ", ".join(f"{h:g}" for h in plan.ladder),
                "points per profile (0 ≤ y/h ≤ 6)": plan.points,
                "kernel": "gaussian3 (also gaussian: companion Couette runs, discrete gap)",
                **{f"study {s.id}": skipped.get(s.id, "run") for s in STUDIES},
                "jobs": jobs, "scheduler": str(scheduler) if scheduler is not None else "none",
                "force": force, "redraw": redraw}
    if "solver" not in skipped:
        from .solver_cases import DX_OVER_H, solver_settings

        settings["solver (MVT, dx/h, ladder, end times)"] = (
            f"dx/h = {DX_OVER_H:g}; {solver_settings(plan.level)}")
    if "discrete" not in skipped:
        from .discrete_cases import GAP_H, gap_settings

        settings["discrete gap (MVT, h, dx/h, kernels)"] = (
            f"h = {GAP_H:g}; {gap_settings(plan.level)}")
    counts = {s: sum(o.status == s for o in outcomes.values()) for s in (AGREES, DISAGREES, NOT_RUN)}
    source = {**{k: "cached" for k in run.cached}, **{k: "computed" for k in run.computed},
              **{k: "failed" for k in run.failed}}
    doc = ReportData(
        title=f"sphverify reproduce ({plan.level}): Souto-Iglesias et al., no-slip wall models",
        settings=settings, versions=_versions(),
        claims=[ClaimRow(c.id, c.statement, c.quantity(), outcomes[c.id].measured,
                         outcomes[c.id].status, c.level, c.figure, c.paper)
                for s in STUDIES for c in s.claims],
        figures=entries,
        timings=[TimingRow(c.label(), c.key, run.records.get(c.key, {}).get("seconds"),
                           source.get(c.key, "missing")) for c in all_cases],
        norms=_norms_or_empty(get, plan),
        summary={**counts, "computed": len(run.computed), "cached": len(run.cached),
                 "failed": len(run.failed), "seconds": time.perf_counter() - t0})

    report_md = out / "report.md"
    atomic_write_text(report_md, render_markdown(doc))
    report_html = out / "report.html"
    atomic_write_text(report_html, render_html(doc, out))
    index = store.write_index(all_cases, run.records, settings)
    claims_json = {"claims": [{"id": r.id, "statement": r.statement, "quantity": r.quantity,
                               "measured": r.measured, "status": r.status,
                               "values": outcomes[r.id].values} for r in doc.claims],
                   "norms": doc.norms, "summary": doc.summary, "versions": doc.versions}
    atomic_write_text(out / "claims.json", json.dumps(claims_json, indent=1, default=float))
    return Reproduction(out, outcomes, run, [out / e.file for e in entries], report_md,
                        report_html, index)


def _norms_or_empty(get, plan):
    try:
        return _fig.norm_table(get, plan)
    except NotRun:
        return []
