"""One marked study through the gate: verdict, optional baseline, record, failure text."""
from __future__ import annotations

import dataclasses
from typing import Callable

from .baseline import Baseline, BaselineError
from .study import ConvergenceStudy, Expectation, StudyRecord, evaluate

__all__ = ["run_gate"]


def run_gate(study: ConvergenceStudy, exp: Expectation, *, name: str, nodeid: str, level: str,
             baseline: Callable[[], Baseline]) -> tuple[StudyRecord, str | None]:
    """Judge `study`; return its record and the failure message (None when it passed).

    The baseline (made by `baseline()` only when the marker asks for one) is compared only
    once the behaviour and order are right, so a failure reports one problem at a time.

    Parameters
    ----------
    study : ConvergenceStudy
        What the test returned.
    exp : Expectation
        What its marker expects.
    name : str
        The study's name in messages.
    nodeid : str
        The test's pytest node id (in the record and the rerun hint).
    level : str
        The run's ``--sph-level``.
    baseline : callable
        ``baseline()`` returns the test's :class:`Baseline`.
    """
    check = evaluate(study, exp, name)
    record = StudyRecord.from_check(check, nodeid=nodeid, level=level,
                                    norm=exp.norm if study.kind == "profiles" else None)
    if not check.passed:
        rerun = f"pytest '{nodeid}'" + (" --sph-level=full" if level == "quick" else "")
        return record, f"{check.message}\n  level: {level}, h = {check.fit.h}; rerun: {rerun}"
    if exp.baseline:
        tolerances = exp.baseline if isinstance(exp.baseline, dict) else {}
        try:
            baseline().check(study, norm=exp.norm, **tolerances)
        except BaselineError as exc:
            return dataclasses.replace(record, passed=False, reason="baseline"), str(exc)
    return record, None
