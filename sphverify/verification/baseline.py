r"""Stored baselines of a study's power law :math:`e \approx C h^p`: order, constant, error per h.

An order test alone misses a bug of the same order (a wrong factor in a kernel), so the
baseline also pins `C` and every error. One JSON file per test, next to it, in the style of
pytest-regressions: ``<test dir>/<test module>/<test name>.json``, holding
``{study name: {level: {"h": [...], "errors": [...], "order": p, "constant": C}}}``.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from .convergence import ConvergenceFit
from ._inputs import json_safe
from .study import ConvergenceStudy, fit_of

__all__ = ["Baseline", "BaselineError", "baseline_path"]

_TOLERANCES = ("order_atol", "constant_rtol", "errors_rtol", "errors_atol")


class BaselineError(AssertionError):
    """The baseline was missing (now written), rewritten, or does not match."""


def baseline_path(test_path: Path, test_name: str) -> Path:
    """``<dir>/<module stem>/<test name>.json``, with characters unsafe in file names replaced.

    Parameters
    ----------
    test_path : Path
        The test module's file.
    test_name : str
        The test's name (parametrized ids included).
    """
    safe = re.sub(r"[^\w.-]+", "_", test_name).strip("_")
    return Path(test_path).parent / Path(test_path).stem / f"{safe}.json"


def _float(x) -> float:
    return float(x)         # float("inf") / float("nan") read the strings _plain writes


def _close(a: float, b: float, atol: float, rtol: float) -> bool:
    return a == b or abs(a - b) <= atol + rtol * abs(b)


@dataclass
class Baseline:
    """Compare (or record) one test's studies against its baseline file.

    Parameters
    ----------
    path : Path
        The JSON file (see :func:`baseline_path`).
    level : str
        The ``--sph-level`` of the run; baselines are kept per level, since the ladder differs.
    regen : bool
        ``--sph-regen``: rewrite instead of compare.
    """

    path: Path
    level: str
    regen: bool = False

    def check(self, study: ConvergenceStudy, *, name: str | None = None, norm: str = "l2",
              order_atol: float = 1e-3, constant_rtol: float = 1e-3, errors_rtol: float = 1e-4,
              errors_atol: float = 0.0) -> ConvergenceFit:
        r"""Compare the study's fit with the stored one, quantity by quantity.

        Passes when :math:`|p - p_0| \le` `order_atol`, :math:`|C - C_0| \le`
        `constant_rtol` :math:`|C_0|` and, at every h,
        :math:`|e - e_0| \le` `errors_atol` + `errors_rtol` :math:`|e_0|`.

        Parameters
        ----------
        study : ConvergenceStudy
        name : str, optional
            Key of this study in the file (default ``study.name`` or ``"study"``), so one test
            may check several studies.
        norm : str, optional
            Profile norm, as for the marker.
        order_atol, constant_rtol, errors_rtol, errors_atol : float, optional
            Per-quantity tolerances, >= 0.

        Returns
        -------
        ConvergenceFit
            The fit that was compared.

        Raises
        ------
        BaselineError
            (an AssertionError) when no baseline existed (it is written; rerun to compare),
            when `regen` rewrote it, or on a mismatch, with a table of quantity, baseline,
            obtained and tolerance.
        InputError
            On a negative tolerance.
        """
        __tracebackhide__ = True
        tols = dict(order_atol=order_atol, constant_rtol=constant_rtol,
                    errors_rtol=errors_rtol, errors_atol=errors_atol)
        for k, v in tols.items():
            if not (isinstance(v, (int, float)) and v >= 0):
                raise InputError(f"`{k}` must be a number >= 0, got {v!r}")
        key = name or study.name or "study"
        fit = fit_of(study, norm)
        entry = {"h": json_safe(fit.h), "errors": json_safe(fit.errors),
                 "order": json_safe(fit.order), "constant": json_safe(fit.constant)}
        data = json.loads(self.path.read_text()) if self.path.exists() else {}
        stored = data.get(key, {}).get(self.level)
        if self.regen or stored is None:
            data.setdefault(key, {})[self.level] = entry
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_text(json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")
            what = "rewritten (--sph-regen)" if self.regen else "did not exist; it was written"
            raise BaselineError(f"sphverify: baseline {key!r} at level {self.level!r} {what}: {self.path}\n"
                                "  check the file and commit it; rerun without --sph-regen to compare")
        problems = self._compare(stored, fit, tols)
        if problems:
            raise BaselineError(
                f"sphverify: {key!r} differs from its baseline at level {self.level!r}\n"
                + "\n".join(problems)
                + f"\n  baseline: {self.path}; if the change is intended, rerun with --sph-regen")
        return fit

    @staticmethod
    def _compare(stored: dict, fit: ConvergenceFit, tols: dict) -> list[str]:
        h0 = [_float(x) for x in stored["h"]]
        if len(h0) != len(fit.h) or not all(math.isclose(a, b, rel_tol=1e-12) for a, b in zip(h0, fit.h)):
            return [f"  the ladder changed: baseline h = {tuple(h0)}, this run h = {fit.h}"]
        rows = []
        check = [("order p", _float(stored["order"]), fit.order, tols["order_atol"], 0.0),
                 ("constant C", _float(stored["constant"]), fit.constant, 0.0, tols["constant_rtol"])]
        check += [(f"error at h={h:g}", _float(e0), e, tols["errors_atol"], tols["errors_rtol"])
                  for h, e0, e in zip(fit.h, stored["errors"], fit.errors)]
        for label, base, got, atol, rtol in check:
            if not _close(got, base, atol, rtol):
                tol = f"atol {atol:g}" if rtol == 0 else (f"rtol {rtol:g}" if atol == 0 else f"atol {atol:g} + rtol {rtol:g}")
                rows.append(f"  {label:<22}{base:>14.6g}{got:>14.6g}   ({tol})")
        if rows:
            rows.insert(0, f"  {'quantity':<22}{'baseline':>14}{'obtained':>14}")
        return rows
