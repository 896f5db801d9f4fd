"""The per-case result cache of ``sphverify reproduce``: one JSON file per finished case.

Layout under the report directory::

    results/<key>.json     # {"case": identity, "seconds": ..., "result": {...}}
    results.json           # index: every case of the last run, its key, file and timing

Each file is written to a temporary name in the same directory and renamed over
the final name (atomic on POSIX and Windows), so that an interrupted run leaves
either a complete file or none, never a truncated one that a rerun would trust.
"""
from __future__ import annotations

import json
from pathlib import Path

from .._io import atomic_write_text
from .cases import Case

__all__ = ["ResultStore"]


class ResultStore:
    """Finished cases on disk, keyed by :attr:`Case.key`.

    Parameters
    ----------
    out : path-like
        The report directory; results go to ``out/results``.
    """

    def __init__(self, out):
        self.out = Path(out)
        self.dir = self.out / "results"

    def path(self, case: Case) -> Path:
        """File of `case`'s result.

        Parameters
        ----------
        case : Case
            The case.

        Returns
        -------
        Path
            ``results/<key>.json`` under the report directory.
        """
        return self.dir / f"{case.key}.json"

    def load(self, case: Case) -> dict | None:
        """The stored record ``{"case", "seconds", "result"}`` of `case`, or None.

        Parameters
        ----------
        case : Case
            The case.

        Returns
        -------
        dict or None

        Notes
        -----
        A file that does not parse or whose identity differs from `case` (a hash
        collision, or a hand-edited file) counts as missing, so it is recomputed.
        """
        try:
            record = json.loads(self.path(case).read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(record, dict) or record.get("case") != case.identity():
            return None
        return record

    def save(self, case: Case, result: dict, seconds: float) -> dict:
        """Write `case`'s result atomically.

        Parameters
        ----------
        case : Case
            The case.
        result : dict
            Its JSON-serialisable result.
        seconds : float
            What computing it cost.

        Returns
        -------
        dict
            The record written, ``{"case", "seconds", "result"}``.
        """
        record = {"case": case.identity(), "seconds": seconds, "result": result}
        atomic_write_text(self.path(case), json.dumps(record))
        return record

    def finished(self) -> int:
        """Number of result files on disk (any version)."""
        return sum(1 for _ in self.dir.glob("*.json"))

    def write_index(self, cases, records: dict, settings: dict) -> Path:
        """Write ``results.json``: the run's settings and, per case, key, file, kind, parameters, seconds.

        Parameters
        ----------
        cases : sequence of Case
            Every case of the run, in order.
        records : dict
            Key -> stored record (see :meth:`load`) of the cases that have one.
        settings : dict
            The report's settings table.

        Returns
        -------
        Path
            The index file.
        """
        index = {"settings": settings, "cases": [
            {"key": c.key, "file": f"results/{c.key}.json", "kind": c.kind, "params": c.p,
             "seconds": records[c.key]["seconds"] if c.key in records else None}
            for c in cases]}
        path = self.out / "results.json"
        atomic_write_text(path, json.dumps(index, indent=1))
        return path
