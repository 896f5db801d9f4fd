"""A user's operator through the gate of ``@pytest.mark.sph_operator`` / the ``sph_verify`` fixture.

Pure (no pytest): parse the marker's arguments into an :class:`OperatorGate`, run
:func:`~sphverify.verification.operator_check.verify_operator`, judge the report and return
an :class:`OperatorRecord` (what the summary, ``--sph-report`` and JUnit XML show) and the
failure text (None when it passed). Importing this module loads numba (through
``operator_check``): the plugin imports it only when a marked test runs.
"""
from __future__ import annotations

from dataclasses import dataclass

from .._validate import choice
from ..errors import InputError
from .operator_check import (MATCH_TOL, REFERENCE_OPERATORS, REFERENCE_WALLS, OperatorAssertionError,
                             OperatorError, OperatorReport, _name, verify_operator)
from .operator_report import _num   # strict-JSON numbers (inf as "inf"), as the report's own
from .verdicts import BEHAVIOURS

__all__ = ["OperatorGate", "OperatorRecord", "GATE_KEYS", "VERIFY_KEYS", "MARKER", "run_operator_gate",
           "judge_report"]

MARKER = "sph_operator"
#: What the gate expects (the rest of the marker's keys go to ``verify_operator``).
GATE_KEYS = ("behaves_like", "operator", "tol", "verdicts")
#: The options of ``verify_operator`` the marker passes on (``kernel`` is required).
VERIFY_KEYS = ("kernel", "dx_over_h", "h", "fields", "Uw", "eta2", "rho0", "periodic", "margin", "perturbation",
               "seed")


def _verdict_spec(field: str, spec) -> tuple:
    """``"converges"``, ``(behaviour,)``, ``(behaviour, order)`` or ``(behaviour, order, tol)`` -> a 3-tuple."""
    items = (spec,) if isinstance(spec, str) else tuple(spec) if isinstance(spec, (tuple, list)) else None
    if items is None or not 1 <= len(items) <= 3:
        raise InputError(f"`verdicts[{field!r}]` must be a behaviour or (behaviour, order[, tol]), got {spec!r}")
    behaviour = choice(f"verdicts[{field!r}]", items[0], BEHAVIOURS, what="behaviour")
    order = None if len(items) < 2 or items[1] is None else float(items[1])
    tol = 0.1 if len(items) < 3 else float(items[2])
    return behaviour, order, tol


@dataclass(frozen=True)
class OperatorGate:
    """What one marked test (or ``sph_verify`` call) expects of its operator.

    Attributes
    ----------
    behaves_like : str or None
        The built-in wall it must equal (:data:`REFERENCE_WALLS`); None: only record.
    operator : str or None
        The fluid operator it must use with that wall (``"mvt"``, ``"mcgvt"``); None: either.
    tol : float
        Largest scaled deviation from the expected model.
    verdicts : dict
        Field -> (behaviour, order or None, order tol) of the first-row error.
    options : dict
        The keyword arguments of ``verify_operator`` (``kernel`` always among them).
    """

    behaves_like: str | None
    operator: str | None
    tol: float
    verdicts: dict
    options: dict

    @classmethod
    def from_arguments(cls, args, kwargs, *, where: str = f"@pytest.mark.{MARKER}") -> "OperatorGate":
        """Parse a marker's (or the fixture's) arguments.

        Parameters
        ----------
        args : tuple
            Positional arguments (none are accepted).
        kwargs : dict
            :data:`GATE_KEYS` and :data:`VERIFY_KEYS`.
        where : str
            How messages name the caller.

        Raises
        ------
        InputError
            A positional argument, an unknown key, no ``kernel``, a bad wall / operator / verdict.
        """
        if args:
            raise InputError(f"{where} takes keyword arguments only, got {len(args)} positional")
        unknown = [k for k in kwargs if k not in GATE_KEYS + VERIFY_KEYS]
        if unknown:
            raise InputError(f"unknown {where} argument(s) {', '.join(unknown)}; valid: "
                             f"{', '.join(GATE_KEYS + VERIFY_KEYS)}")
        if "kernel" not in kwargs:
            raise InputError(f"{where} needs `kernel` (the kernel the operator uses, e.g. kernel='wendland-c2')")
        wall = kwargs.get("behaves_like")
        if wall is not None:
            choice("behaves_like", wall, REFERENCE_WALLS, what="wall")
        op = kwargs.get("operator")
        if op is not None:
            choice("operator", op, REFERENCE_OPERATORS, what="operator")
        verdicts = kwargs.get("verdicts") or {}
        if not isinstance(verdicts, dict):
            raise InputError(f"`verdicts` must be a dict field -> behaviour or (behaviour, order[, tol]), "
                             f"got {type(verdicts).__name__}")
        return cls(behaves_like=wall, operator=op, tol=kwargs.get("tol", MATCH_TOL),
                   verdicts={str(f): _verdict_spec(str(f), s) for f, s in verdicts.items()},
                   options={k: kwargs[k] for k in VERIFY_KEYS if k in kwargs})

    @property
    def model(self) -> str | None:
        """The expected model, ``"wall"`` or ``"wall × operator"``; None when not gated on one."""
        if self.behaves_like is None:
            return None
        return self.behaves_like + ("" if self.operator is None else f" × {self.operator}")

    @property
    def expected(self) -> str:
        """The summary's "expected" cell."""
        parts = [] if self.model is None else [self.model]
        for f, (b, order, _tol) in self.verdicts.items():
            parts.append(f"{f}: {b}" + ("" if order is None else f" {order:g}"))
        return "; ".join(parts) or "(record only)"


@dataclass(frozen=True)
class OperatorRecord:
    """One gated operator, as the summary, ``--sph-report`` and JUnit XML show it.

    Attributes
    ----------
    nodeid : str
        The test's pytest node id.
    name : str
        The operator's name.
    expected : str
        What was expected (``"(record only)"`` for ``behaves_like=None`` and no verdicts).
    nearest : str or None
        The nearest built-in model (``"wall × operator"``); None when the operator failed.
    deviation : float or None
        Its scaled deviation.
    factor : float or None
        The constant factor c of the fluid operator.
    passed : bool
        The gate passed (always True for a record-only gate that ran).
    reason : str
        Why it failed (``""`` when it passed).
    report : dict or None
        ``OperatorReport.to_dict()``.
    markdown : str or None
        ``OperatorReport.to_markdown()``.
    """

    nodeid: str
    name: str
    expected: str
    nearest: str | None
    deviation: float | None
    factor: float | None
    passed: bool
    reason: str
    report: dict | None
    markdown: str | None

    def to_dict(self) -> dict:
        """The record as strict-JSON data (no NaN / inf)."""
        return {"nodeid": self.nodeid, "name": self.name, "expected": self.expected, "nearest": self.nearest,
                "deviation": _num(self.deviation), "factor": _num(self.factor), "passed": self.passed,
                "reason": self.reason, "report": self.report, "markdown": self.markdown}

    def properties(self) -> list:
        """``(name, value)`` pairs for JUnit XML (``record_property`` style)."""
        return [(f"sphverify_operator_{k}", getattr(self, k))
                for k in ("expected", "nearest", "deviation", "factor", "passed", "reason")]


def judge_report(report: OperatorReport, gate: OperatorGate, *, nodeid: str) -> tuple[OperatorRecord, str | None]:
    """Judge `report` against `gate`; return its record and the failure text (None when it passed).

    Every check runs (the model, then each verdict), so one failure lists every problem.

    Parameters
    ----------
    report : OperatorReport
        What ``verify_operator`` found.
    gate : OperatorGate
        What the test expects.
    nodeid : str
        The test's pytest node id.

    Raises
    ------
    InputError
        A bad ``tol`` or a verdict for a field the report did not run.
    """
    messages, reasons = [], []
    checks = []     # (reason, check, keep the message's table: the full report has the deviation table)
    if gate.behaves_like is not None:
        checks.append((f"not {gate.model}", False,
                       lambda: report.assert_behaves_like(gate.behaves_like, operator=gate.operator, tol=gate.tol)))
    for f, (b, order, tol) in gate.verdicts.items():
        checks.append((f"verdict {f}", True, lambda f=f, b=b, order=order, tol=tol:
                       report.assert_verdict(f, b, order, tol=tol)))
    for reason, table, check in checks:
        try:
            check()
        except OperatorAssertionError as exc:
            messages.append(str(exc) if table else str(exc).splitlines()[0])
            reasons.append(reason)
    bl = report.behaves_like
    record = OperatorRecord(nodeid=nodeid, name=report.name, expected=gate.expected, nearest=bl.label,
                            deviation=float(bl.deviation), factor=report.fluid.factor, passed=not reasons,
                            reason=", ".join(reasons), report=report.to_dict(), markdown=report.to_markdown())
    if not reasons:
        return record, None
    head = f"sphverify: {nodeid}: nearest model {bl.label}, deviation {bl.deviation:.3g}"
    return record, "\n".join([head, *messages, "", str(report)])


def run_operator_gate(operator, gate: OperatorGate, *, nodeid: str) -> tuple[OperatorReport | None, OperatorRecord,
                                                                           str | None]:
    """Run ``verify_operator(operator, **gate.options)`` and judge it.

    Parameters
    ----------
    operator : callable
        The user's operator (what the marked test returned).
    gate : OperatorGate
        What the test expects.
    nodeid : str
        The test's pytest node id.

    Returns
    -------
    (OperatorReport or None, OperatorRecord, str or None)
        The report (None when the operator failed), the record, the failure text.

    Raises
    ------
    InputError
        A bad option of ``verify_operator`` or of the gate (not :class:`OperatorError`: an
        operator that raised or returned garbage is a failed record).
    """
    try:
        report = verify_operator(operator, **gate.options)
    except OperatorError as exc:
        record = OperatorRecord(nodeid=nodeid, name=_name(operator), expected=gate.expected, nearest=None,
                                deviation=None, factor=None, passed=False, reason="operator error", report=None,
                                markdown=None)
        return None, record, f"sphverify: {nodeid}: the operator failed: {exc}"
    record, failure = judge_report(report, gate, nodeid=nodeid)
    return report, record, failure
