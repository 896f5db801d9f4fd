"""File helpers usable from any layer: atomic writes and writable-directory checks.

A file is written to a temporary name in the same directory and renamed over the
final name (atomic on POSIX and Windows), so that an interrupted run leaves either
a complete file or none, never a truncated one that a rerun would trust.
"""
from __future__ import annotations

import os
import secrets
import tempfile
from pathlib import Path

from .errors import InputError

__all__ = ["atomic_write_bytes", "atomic_write_text", "check_writable"]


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
