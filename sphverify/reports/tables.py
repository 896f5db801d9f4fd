"""Plain-text tables for the terminal."""
from __future__ import annotations

__all__ = ["format_table"]


def format_table(headers, rows, formats) -> str:
    """Right-aligned columns of text, one header line and one line per row.

    Parameters
    ----------
    headers : sequence of str
        Column titles.
    rows : iterable of sequences
        The values, one sequence per row, as many as `headers`.
    formats : sequence of str
        A format spec per column (``".4f"``, ``".3e"``).

    Returns
    -------
    str
        The table, lines joined by newlines (no trailing newline).
    """
    cells = [[format(v, f) for v, f in zip(r, formats)] for r in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells)) if cells else len(h)
              for i, h in enumerate(headers)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(headers, widths))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    return "\n".join(lines)
