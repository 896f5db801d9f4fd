"""The session's list of convergence studies: terminal summary, JSON and Markdown reports."""
from __future__ import annotations

import json
from pathlib import Path

from .study import StudyRecord

__all__ = ["StudyLog"]

_COLUMNS = (("study", "study"), ("expected", "expected"), ("observed", "observed"), ("result", "result"))


def _row(r: dict) -> dict:
    """The record plus the summary's cells: the test id (and the study's own name, if it has
    one) and PASS / FAIL (reason)."""
    named = r["name"] != r["nodeid"].rpartition("::")[2]
    return {**r, "study": r["nodeid"] + (f" [{r['name']}]" if named else ""),
            "result": "PASS" if r["passed"] else f"FAIL ({r['reason']})"}


class StudyLog:
    """Records of every study a session ran; on an xdist controller, merged from the workers."""

    def __init__(self):
        self.records: list[dict] = []

    def add(self, record: StudyRecord) -> None:
        """Append a record.

        Parameters
        ----------
        record : StudyRecord
            One judged study (stored as its dict).
        """
        self.records.append(record.to_dict())

    def dumps(self) -> str:
        """This process's records as JSON (what an xdist worker sends to the controller)."""
        return json.dumps(self.records, allow_nan=False)

    def merge(self, text: str) -> None:
        """Append the records another process sent.

        Parameters
        ----------
        text : str
            The :meth:`dumps` of that process (an xdist worker).
        """
        self.records.extend(json.loads(text))

    def sorted(self) -> list[dict]:
        return sorted(self.records, key=lambda r: (r["nodeid"], r["name"]))

    def summary_lines(self) -> list[str]:
        """A fixed-width table: study, expected, observed, PASS/FAIL."""
        rows = [_row(r) for r in self.sorted()]
        widths = [max(len(title), *(len(str(r[key])) for r in rows)) for title, key in _COLUMNS]
        fmt = "  ".join(f"{{:<{w}}}" for w in widths)
        lines = [fmt.format(*(t for t, _ in _COLUMNS)).rstrip()]
        lines += [fmt.format(*(str(r[k]) for _, k in _COLUMNS)).rstrip() for r in rows]
        n_fail = sum(not r["passed"] for r in rows)
        lines.append(f"{len(rows)} studies, {len(rows) - n_fail} passed, {n_fail} failed")
        return lines

    def markdown(self) -> str:
        rows = [_row(r) for r in self.sorted()]
        out = ["# sphverify convergence studies", "",
               "| study | level | expected | observed | fitted | result |",
               "|---|---|---|---|---|---|"]
        for r in rows:
            cells = [f"`{r['study']}`", r["level"], r["expected"], r["observed"], r["fitted"],
                     r["result"]]
            out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |")
        n_fail = sum(not r["passed"] for r in rows)
        out += ["", f"{len(rows)} studies, {len(rows) - n_fail} passed, {n_fail} failed", ""]
        return "\n".join(out)

    def write(self, path) -> tuple[Path, Path]:
        """Write ``PATH.json`` and ``PATH.md`` (the suffix of `path` is replaced).

        Parameters
        ----------
        path : str or Path
            The report's path; its directory is created if missing.

        Returns
        -------
        (Path, Path)
            The JSON and the Markdown file written.
        """
        path = Path(path)
        js, md = path.with_suffix(".json"), path.with_suffix(".md")
        js.parent.mkdir(parents=True, exist_ok=True)
        js.write_text(json.dumps({"studies": self.sorted()}, indent=2, allow_nan=False) + "\n")
        md.write_text(self.markdown())
        return js, md
