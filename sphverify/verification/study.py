"""What a convergence test returns, and how the plugin judges it against its marker."""
from __future__ import annotations

import os
from dataclasses import KW_ONLY, asdict, dataclass, field

import numpy as np

from .._validate import choice
from ..errors import InputError
from ._inputs import finite, json_safe, ladder, nonnegative_samples, samples
from .asserts import Check, check_converges, check_diverges, check_stagnates
from .convergence import observed_order
from .norms import NORMS, error_norms
from .verdicts import BEHAVIOURS, classify

__all__ = ["ConvergenceStudy", "Expectation", "StudyRecord", "StudyNotCheckedError", "evaluate"]


class StudyNotCheckedError(RuntimeError):
    """A test returned a study that no sphverify plugin was there to check."""


@dataclass(frozen=True, eq=False)
class ConvergenceStudy:
    """Results of one quantity at a ladder of h, as a test marked ``convergence`` returns it.

    Give exactly one of

    - ``errors``: error magnitudes (>= 0), one per h;
    - ``values`` and ``exact``: scalar values, one per h, and the exact value (the error is
      ``|values - exact|``);
    - ``values``, ``exact`` and ``y``: one profile per h on the nodes ``y`` (one array for
      all h, or one per h); ``exact`` is a number, a profile on a shared ``y``, or one per
      h. The marker's ``norm`` (``linf``, ``l2``, ``l1``, see :func:`error_norms`) turns
      each profile error into one number.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    values, exact, errors, y
        As above (keyword-only, as is `name`).
    name : str, optional
        Shown in the summary and the failure header; defaults to the test's id.

    Raises
    ------
    InputError
        On bad or inconsistent input (the message names the argument).

    Notes
    -----
    pytest does not check what a test returns (pytest >= 8.4 only warns), so a returned study
    nobody checks would pass silently. To prevent that, a study fails the test itself when
    pytest's own return-value check probes it (``hasattr(result, "__await__")``) while a test
    is running: that probe is reached only when no sphverify plugin took the study, i.e. the
    plugin is disabled (``-p no:sphverify``, or plugin autoload turned off) or the test lacks
    the ``convergence`` marker. The error is :class:`StudyNotCheckedError`, saying so.
    """

    h: tuple
    _: KW_ONLY                      # everything after `h` is named
    values: tuple | None = None
    exact: object = None
    errors: tuple | None = None
    y: tuple | None = None
    name: str | None = None

    def __post_init__(self):
        h = ladder("h", self.h)
        n = h.size
        put = lambda k, v: object.__setattr__(self, k, v)   # noqa: E731 (frozen dataclass)
        put("h", tuple(map(float, h)))
        if (self.errors is None) == (self.values is None):
            raise InputError("give exactly one of `errors` or `values` (with `exact`) to ConvergenceStudy")
        if self.errors is not None:
            if self.exact is not None or self.y is not None:
                raise InputError("`exact` and `y` go with `values`, not with `errors`")
            put("errors", tuple(map(float, nonnegative_samples("errors", self.errors, n))))
            return
        if self.exact is None:
            raise InputError("`values` needs `exact`, the exact value (or profile) to compare with")
        if self.y is None:
            put("values", tuple(map(float, samples("values", self.values, n))))
            put("exact", finite("exact", self.exact))
            return
        ys = self._per_h("y", self.y, n)
        vals = self._per_h("values", self.values, n)
        try:
            ex = self._per_h("exact", self.exact, n)
        except InputError:
            ex = (self.exact,) * n       # a number, or one profile on a shared y
        for i in range(n):
            error_norms(ys[i], vals[i], ex[i])       # validates shapes and values now, not later
        put("y", ys)
        put("values", vals)
        put("exact", ex)

    @staticmethod
    def _per_h(name: str, a, n: int) -> tuple:
        """One 1-D array per h: a sequence of n arrays, or one array shared by all h."""
        if isinstance(a, (list, tuple)) and len(a) == n and all(np.ndim(x) == 1 for x in a):
            return tuple(np.asarray(x, dtype=float) for x in a)
        arr = np.asarray(a, dtype=float)
        if arr.ndim == 2 and arr.shape[0] == n:
            return tuple(arr)
        if arr.ndim == 1 and name != "values":
            return (arr,) * n
        raise InputError(f"`{name}` must hold one profile per h ({n}) for a profile study, "
                         f"got shape {np.shape(a)}")

    @property
    def kind(self) -> str:
        """``"errors"``, ``"values"`` or ``"profiles"``."""
        return "errors" if self.errors is not None else ("profiles" if self.y is not None else "values")

    def errors_for(self, norm: str = "l2") -> np.ndarray:
        """Error magnitude per h.

        Parameters
        ----------
        norm : {"l2", "linf", "l1"}
            The profile norm (profile studies only; ignored by the others, but checked).

        Returns
        -------
        ndarray
            Shape ``(len(h),)``.
        """
        choice("norm", norm, NORMS)
        if self.kind == "errors":
            return np.array(self.errors)
        if self.kind == "values":
            return np.abs(np.array(self.values) - self.exact)
        return np.array([error_norms(y, v, e)[norm] for y, v, e in zip(self.y, self.values, self.exact)])

    def __getattr__(self, attr):
        # Reached only for missing attributes; see Notes for why the await probe fails a test.
        if attr in ("__await__", "__aiter__") and os.environ.get("PYTEST_CURRENT_TEST"):
            raise StudyNotCheckedError(
                f"the test returned a sphverify ConvergenceStudy{' ' + repr(self.name) if self.name else ''}"
                " that nothing checked: the sphverify pytest plugin is not active (disabled with"
                " `-p no:sphverify`, or PYTEST_DISABLE_PLUGIN_AUTOLOAD is set without"
                " `-p sphverify.verification.plugin`), or the test lacks"
                " @pytest.mark.convergence(...). Without both, the study would pass unchecked.")
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {attr!r}")


_DEFAULTS = {"converges": (2.0, 0.1), "diverges": (1.0, 0.05), "stagnates": (None, 0.01)}
_MARKER_KEYS = ("behaviour", "order", "tol", "limit", "norm", "baseline")


@dataclass(frozen=True)
class Expectation:
    """The ``convergence`` marker's arguments, with defaults filled in.

    ``behaviour`` is ``converges`` (``order`` default 2, ``tol`` 0.1), ``diverges``
    (``order`` is the exponent of :math:`h^{-p}`, default 1, ``tol`` 0.05) or ``stagnates``
    (``limit`` optional, ``tol`` 0.01 on the error limit). ``norm`` picks the profile norm;
    ``baseline`` (True or a dict of tolerances for :meth:`Baseline.check`) also compares the
    fit with the stored baseline.
    """

    behaviour: str = "converges"
    order: float | None = 2.0
    tol: float = 0.1
    limit: float | None = None
    norm: str = "l2"
    baseline: object = False

    @classmethod
    def from_marker(cls, args: tuple, kwargs: dict) -> "Expectation":
        """The expectation of a ``@pytest.mark.convergence(...)`` marker.

        Parameters
        ----------
        args : tuple
            The marker's positional arguments (none are allowed).
        kwargs : dict
            Its keyword arguments: ``behaviour``, ``order``, ``tol``, ``limit``, ``norm``,
            ``baseline``.

        Raises
        ------
        InputError
            Positional arguments, unknown keys or values, or options that do not apply to
            the behaviour.
        TypeError
            A `baseline` that is neither a bool nor a dict.
        """
        if args:
            raise InputError("@pytest.mark.convergence takes keyword arguments only "
                             f"({', '.join(_MARKER_KEYS)}), got positional {args!r}")
        unknown = sorted(set(kwargs) - set(_MARKER_KEYS))
        if unknown:
            raise InputError(f"unknown @pytest.mark.convergence argument(s) {', '.join(unknown)}; "
                             f"valid: {', '.join(_MARKER_KEYS)}")
        behaviour = choice("behaviour", kwargs.get("behaviour", "converges"), BEHAVIOURS)
        order, tol = _DEFAULTS[behaviour]
        if behaviour == "stagnates" and "order" in kwargs:
            raise InputError("`order` does not apply to behaviour='stagnates'; use `limit` and `tol`")
        order = None if kwargs.get("order", order) is None else finite("order", kwargs.get("order", order))
        tol = finite("tol", kwargs.get("tol", tol))
        limit = kwargs.get("limit")
        if limit is not None and behaviour != "stagnates":
            raise InputError("`limit` applies to behaviour='stagnates' only")
        norm = choice("norm", kwargs.get("norm", "l2"), NORMS)
        baseline = kwargs.get("baseline", False)
        if not isinstance(baseline, (bool, dict)):
            raise TypeError(f"`baseline` must be True/False or a dict of tolerances, got {type(baseline).__name__}")
        return cls(behaviour, order, tol, None if limit is None else finite("limit", limit), norm, baseline)


def evaluate(study: ConvergenceStudy, exp: Expectation, name: str) -> Check:
    """Judge `study` against `exp` with the same checks as the ``assert_*`` helpers.

    Parameters
    ----------
    study : ConvergenceStudy
        What the test returned.
    exp : Expectation
        What its marker expects.
    name : str
        The check's name in messages.

    Returns
    -------
    Check
    """
    h, e = study.h, study.errors_for(exp.norm)
    if study.kind == "values":        # classify the signed values: better limit estimates
        args, show = (h, study.values, study.exact), True
    else:
        args, show = (h, e, 0.0), False
    if exp.behaviour == "converges":
        verdict = classify(*args) if show else None
        return check_converges(h, e, order=exp.order, tol=exp.tol, name=name, verdict=verdict)
    if exp.behaviour == "diverges":
        return check_diverges(*args, exponent=exp.order, tol=exp.tol, name=name, show_values=show)
    return check_stagnates(*args, tol=exp.tol, limit=exp.limit, name=name, show_values=show)


@dataclass(frozen=True)
class StudyRecord:
    """One study's outcome as the summary and the reports show it (JSON-friendly)."""

    name: str
    nodeid: str
    expected: str
    observed: str
    fitted: str
    passed: bool
    reason: str
    h: tuple
    errors: tuple
    order: object
    order_ci: object
    constant: object
    limit: object
    level: str
    norm: str | None
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_check(cls, check: Check, *, nodeid: str, level: str, norm: str | None) -> "StudyRecord":
        """The record of `check` (JSON-safe numbers).

        Parameters
        ----------
        check : Check
            The judged study.
        nodeid : str
            The test's pytest node id.
        level : str
            The run's ``--sph-level``.
        norm : str or None
            The profile norm used (None for error and value studies).
        """
        fit, v = check.fit, check.verdict
        return cls(name=check.name, nodeid=nodeid,
                   expected=f"{check.expected_behaviour}, {check.expected}", observed=check.observed,
                   fitted=check.fitted, passed=check.passed, reason=check.reason,
                   h=json_safe(fit.h), errors=json_safe(fit.errors), order=json_safe(fit.order),
                   order_ci=json_safe(fit.order_ci), constant=json_safe(fit.constant),
                   limit=json_safe(v.limit), level=level, norm=norm)

    def to_dict(self) -> dict:
        return asdict(self)


def fit_of(study: ConvergenceStudy, norm: str = "l2"):
    """The power-law fit of the study's errors (what a baseline stores).

    Parameters
    ----------
    study : ConvergenceStudy
        The study.
    norm : {"l2", "linf", "l1"}, optional
        The profile norm (profile studies).

    Returns
    -------
    ConvergenceFit
    """
    return observed_order(study.h, study.errors_for(norm))
