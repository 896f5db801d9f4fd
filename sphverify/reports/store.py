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
import os
import secrets
import tempfile
from pathlib import Path

from ..errors import InputError
from .cases import Case

__all__ = ["ResultStore", "check_writable", "atomic_write_text", "atomic_write_bytes"]


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write `data` to `path` through a temporary file and a rename."""
    path = Path(path)
    # open(..., "xb") rather than mkstemp: the file gets the umask's permissions (mkstemp's
    # 0600 would make report.html unreadable to anyone else), and "x" never clobbers
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "xb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:  # also KeyboardInterrupt: never leave the temporary behind
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def atomic_write_text(path: Path, text: str) -> None:
    """Write UTF-8 `text` to `path` atomically (see :func:`atomic_write_bytes`)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def check_writable(out, sub: str = "results") -> Path:
    """Create `out` (and ``out/<sub>``; ``sub=""``: `out` alone) and prove a file can be written there.

    Called before any computation, so that a typo in ``--out`` costs nothing.

    Raises
    ------
    InputError
        If the directory cannot be created or written (a parent is a regular
        file, no permission, read-only file system, ...).
    """
    out = Path(out)
    target = out / sub if sub else out
    try:
        target.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=target, prefix=".probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"output directory `--out` {str(out)!r} cannot be written: "
                         f"{exc.strerror or exc}") from None
    return out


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
        """File of `case`'s result."""
        return self.dir / f"{case.key}.json"

    def load(self, case: Case) -> dict | None:
        """The stored record ``{"case", "seconds", "result"}`` of `case`, or None.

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
        """Write `case`'s result atomically; returns the record written."""
        record = {"case": case.identity(), "seconds": seconds, "result": result}
        atomic_write_text(self.path(case), json.dumps(record))
        return record

    def finished(self) -> int:
        """Number of result files on disk (any version)."""
        return sum(1 for _ in self.dir.glob("*.json"))

    def write_index(self, cases, records: dict, settings: dict) -> Path:
        """Write ``results.json``: the run's settings and, per case, key, file, kind, parameters, seconds."""
        index = {"settings": settings, "cases": [
            {"key": c.key, "file": f"results/{c.key}.json", "kind": c.kind, "params": c.p,
             "seconds": records[c.key]["seconds"] if c.key in records else None}
            for c in cases]}
        path = self.out / "results.json"
        atomic_write_text(path, json.dumps(index, indent=1))
        return path
