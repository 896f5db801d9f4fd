"""Assertion helpers for convergence gates, with a readable failure table.

Each ``assert_*`` has a ``check_*`` twin that returns the :class:`Check` instead of raising;
the pytest plugin uses the twins, so a marked study and a direct call report identically.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np  # noqa: F401  (used by the doctests)

from ..errors import InputError
from ._inputs import finite, ladder, nonnegative_samples
from .convergence import ConvergenceFit
from .verdicts import Verdict, classify

__all__ = ["Check", "ConvergenceAssertionError", "check_converges", "check_diverges",
           "check_stagnates", "assert_converges", "assert_diverges", "assert_stagnates",
           "format_table"]


class ConvergenceAssertionError(AssertionError):
    """A convergence gate failed; ``.check`` holds the :class:`Check` behind the message.

    Parameters
    ----------
    check : Check
        The failed check; its ``message`` is the error's message.
    """

    def __init__(self, check: "Check"):
        super().__init__(check.message)
        self.check = check


@dataclass(frozen=True)
class Check:
    """Outcome of one gate.

    Attributes
    ----------
    name : str
        What was checked (the helper's name, or the study's).
    expected_behaviour, observed_behaviour : str
        One of ``converges``, ``stagnates``, ``diverges``.
    expected : str
        The expectation after the behaviour, e.g. ``order 2 +/- 0.1``, ``at error 0.5 +/- 0.01``.
    fitted : str
        The fitted quantity with its interval, e.g. ``order 1.020 +/- 0.030 (95 % CI ...)``.
    passed : bool
    reason : str
        Why it failed (``order too low``, ...); empty when it passed.
    verdict : Verdict
        The classification of the sequence.
    show_values : bool
        Whether the table has a value column (False when only errors were given).
    """

    name: str
    expected_behaviour: str
    expected: str
    observed_behaviour: str
    fitted: str
    passed: bool
    reason: str
    verdict: Verdict
    show_values: bool

    @property
    def fit(self) -> ConvergenceFit:
        return self.verdict.fit

    @property
    def observed(self) -> str:
        """The verdict in words, e.g. ``converges at order 1.02``."""
        return self.verdict.describe()

    @property
    def message(self) -> str:
        """The failure text: header, table of h/value/error/local order, fitted order, verdict."""
        head = f"sphverify: {self.name}: {self.reason or 'passed'}"
        table = format_table(self.fit, self.verdict.values if self.show_values else None)
        tail = (f"  expected {self.expected_behaviour}, {self.expected}; fitted {self.fitted}"
                f" -> verdict: {self.observed}")
        lines = [head, table, tail]
        if self.fit.asymptotic is False:
            lines.append("  note: the local orders differ from the fit by more than 0.1: "
                         "the ladder is not in the asymptotic range")
        return "\n".join(lines)


def _num(x: float, fmt: str) -> str:
    return "-" if math.isnan(x) else ("inf" if x == math.inf else ("-inf" if x == -math.inf else format(x, fmt)))


def format_table(fit: ConvergenceFit, values=None) -> str:
    """Rows of h, value (if given), error and the local order to the previous row.

    Parameters
    ----------
    fit : ConvergenceFit
        The fit whose h, errors and local orders are shown.
    values : sequence of float, optional
        The values behind the errors, one per h (a value study).

    Returns
    -------
    str
        The table, one line per h after a header.
    """
    cols = ["h"] + (["value"] if values is not None else []) + ["error", "local order"]
    widths = [10] + ([14] if values is not None else []) + [12, 13]
    rows = ["".join(f"{c:>{w}}" for c, w in zip(cols, widths))]
    for i, (h, e) in enumerate(zip(fit.h, fit.errors)):
        cells = [f"{h:.4g}"] + ([f"{values[i]:.6g}"] if values is not None else [])
        cells += [f"{e:.3e}", "-" if i == 0 else _num(fit.local_orders[i - 1], ".3f")]
        rows.append("".join(f"{c:>{w}}" for c, w in zip(cells, widths)))
    return "\n".join(rows)


def _fitted(fit: ConvergenceFit, sign: float = 1.0, exact_at_finest: bool = False) -> str:
    p = math.inf * sign if exact_at_finest else sign * fit.order
    if exact_at_finest or fit.order_ci is None:
        why = "error 0 at the finest h" if math.isinf(p) else "two points: no confidence interval"
        return f"{_num(p, '.3f')} ({why})"
    lo, hi = sorted(sign * c for c in fit.order_ci)
    return (f"{p:.3f} +/- {fit.half_width:.3f} "
            f"({100 * fit.confidence:g} % CI {lo:.3f} to {hi:.3f})")


def _tolerance(name: str, tol) -> float:
    tol = finite(name, tol)
    if tol < 0:
        raise InputError(f"`{name}` must be >= 0, got {tol!r}")
    return tol


def _order_check(name, verdict, show_values, target, tol, sign, behaviour, word) -> Check:
    # sign = +1: the order of e ~ h^p; sign = -1: the exponent of e ~ h^-p
    exact = verdict.order == math.inf          # error 0 at the finest h: faster than any power
    p = math.inf * sign if exact else sign * verdict.fit.order
    passed = abs(p - target) <= tol
    reason = "" if passed else f"{word} too {'low' if p < target else 'high'}"
    return Check(name=name, expected_behaviour=behaviour, expected=f"{word} {target:g} +/- {tol:g}",
                 observed_behaviour=verdict.behaviour, fitted=f"{word} {_fitted(verdict.fit, sign, exact)}",
                 passed=passed, reason=reason, verdict=verdict, show_values=show_values)


def _errors_verdict(h, errors) -> Verdict:
    h = ladder("h", h)
    e = nonnegative_samples("errors", errors, h.size)
    return classify(h, e, 0.0)      # e = |e - 0|: the same classification as for values


def check_converges(h, errors, *, order=2, tol=0.1, name="assert_converges", verdict=None) -> Check:
    """:func:`assert_converges` without raising.

    Parameters
    ----------
    h, errors, order, tol
        As for :func:`assert_converges`.
    name : str, optional
        The check's name in its message (the test's or the helper's).
    verdict : Verdict, optional
        A classification of the values behind `errors` (``classify(h, values, exact)``): then
        it is judged instead of the errors, and the message shows the values.

    Returns
    -------
    Check
        ``check.passed`` says whether the assertion holds.
    """
    order, tol = finite("order", order), _tolerance("tol", tol)
    show = verdict is not None
    verdict = verdict if show else _errors_verdict(h, errors)
    return _order_check(name, verdict, show, order, tol, 1.0, "converges", "order")


def check_diverges(h, values, exact, *, exponent=1, tol=0.05, name="assert_diverges",
                   show_values=True) -> Check:
    """:func:`assert_diverges` without raising.

    Parameters
    ----------
    h, values, exact, exponent, tol
        As for :func:`assert_diverges`.
    name : str, optional
        The check's name in its message.
    show_values : bool, optional
        Show the values (not only the errors) in the message's table.

    Returns
    -------
    Check
    """
    exponent, tol = finite("exponent", exponent), _tolerance("tol", tol)
    return _order_check(name, classify(h, values, exact), show_values, exponent, tol, -1.0,
                        "diverges", "exponent")


def check_stagnates(h, values, exact, *, tol=1e-2, limit=None, name="assert_stagnates",
                    show_values=True) -> Check:
    """:func:`assert_stagnates` without raising.

    Parameters
    ----------
    h, values, exact, tol, limit
        As for :func:`assert_stagnates`.
    name : str, optional
        The check's name in its message.
    show_values : bool, optional
        Show the values (not only the errors) in the message's table.

    Returns
    -------
    Check
    """
    tol = _tolerance("tol", tol)
    verdict = classify(h, values, exact)
    if limit is None:
        expected = f"at an error > {tol:g}"
        ok_limit = verdict.limit > tol
    else:
        limit = finite("limit", limit)
        expected = f"at error {limit:g} +/- {tol:g}"
        ok_limit = abs(verdict.limit - limit) <= tol
    if verdict.behaviour != "stagnates":
        reason = f"does not stagnate, it {verdict.behaviour}"
    elif not ok_limit:
        reason = (f"error limit {verdict.limit:.4g} is not > {tol:g}" if limit is None else
                  f"error limit {verdict.limit:.4g} differs from {limit:g} by more than {tol:g}")
    else:
        reason = ""
    return Check(name=name, expected_behaviour="stagnates", expected=expected,
                 observed_behaviour=verdict.behaviour,
                 fitted=f"log-log slope {_fitted(verdict.fit, 1.0, verdict.order == math.inf)}",
                 passed=not reason, reason=reason, verdict=verdict, show_values=show_values)


def _raise_unless(check: Check) -> Check:
    __tracebackhide__ = True
    if not check.passed:
        raise ConvergenceAssertionError(check)
    return check


def assert_converges(h, errors, *, order=2, tol=0.1) -> Check:
    r"""Assert that errors fall like :math:`h^{p}` with :math:`|p - \text{order}| \le \text{tol}`.

    The fitted `p` is the least-squares slope of :math:`\ln e` against :math:`\ln h`
    (:func:`observed_order`). The bound is two-sided: converging much faster than expected
    also fails, since it usually means the test does not exercise what it claims.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    errors : array_like
        Error magnitudes, finite and >= 0, one per h. A zero error is allowed (see
        :func:`observed_order`); zero at the finest h counts as order ``inf``.
    order : float, optional
        Expected order.
    tol : float, optional
        Allowed |p - order|, >= 0.

    Returns
    -------
    Check
        On success.

    Raises
    ------
    ConvergenceAssertionError
        An AssertionError whose message has the table of h, error and local order and the
        fitted order with its 95 % interval (or says there is none, with two points).
    InputError
        On bad input (see :func:`observed_order`).

    Examples
    --------
    >>> hs = np.array([0.1, 0.05, 0.025])
    >>> assert_converges(hs, 0.3 * hs**2, order=2, tol=0.05).passed
    True
    """
    __tracebackhide__ = True
    return _raise_unless(check_converges(h, errors, order=order, tol=tol))


def assert_diverges(h, values, exact, *, exponent=1, tol=0.05) -> Check:
    r"""Assert that :math:`|v - v_\text{exact}|` grows like :math:`h^{-p}`, :math:`|p - \text{exponent}| \le \text{tol}`.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    values : array_like
        Computed values, finite, one per h.
    exact : float
        Exact value.
    exponent : float, optional
        Expected `p` (> 0 for a singular result, e.g. 1 for a 1/h blow-up).
    tol : float, optional
        Allowed |p - exponent|.

    Returns
    -------
    Check

    Raises
    ------
    ConvergenceAssertionError
        With the table of h, value, error, local order and the fitted exponent.
    InputError
        On bad input.

    Examples
    --------
    >>> hs = np.array([0.1, 0.05, 0.025])
    >>> assert_diverges(hs, 1.0 + 0.2 / hs, 1.0, exponent=1).passed
    True
    """
    __tracebackhide__ = True
    return _raise_unless(check_diverges(h, values, exact, exponent=exponent, tol=tol))


def assert_stagnates(h, values, exact, *, tol=1e-2, limit=None) -> Check:
    r"""Assert that :math:`|v - v_\text{exact}|` tends to a non-zero limit as h -> 0.

    The limit is estimated as in :func:`classify` (Richardson extrapolation of the three
    finest values). Without `limit` it must exceed `tol`; with `limit`, lie within `tol` of it.

    Parameters
    ----------
    h : array_like
        Resolutions, 1-D, > 0, strictly monotone, at least 2.
    values : array_like
        Computed values, finite, one per h.
    exact : float
        Exact value.
    tol : float, optional
        Absolute tolerance on the error limit, >= 0.
    limit : float, optional
        Expected error limit.

    Returns
    -------
    Check
        ``check.verdict.limit`` is the estimated limit.

    Raises
    ------
    ConvergenceAssertionError
        With the table and the verdict (e.g. ``converges at order 2``) or the limit found.
    InputError
        On bad input.

    Examples
    --------
    >>> hs = np.array([0.1, 0.05, 0.025])
    >>> round(assert_stagnates(hs, 2.5 + hs**2, 2.0, limit=0.5).verdict.limit, 9)
    0.5
    """
    __tracebackhide__ = True
    return _raise_unless(check_stagnates(h, values, exact, tol=tol, limit=limit))
