"""The session's convergence studies and operator gates: terminal summary, JSON and Markdown reports."""
from __future__ import annotations

import json
from pathlib import Path

from .study import StudyRecord

__all__ = ["StudyLog"]

_COLUMNS = (("study", "study"), ("expected", "expected"), ("observed", "observed"), ("result", "result"))
_OP_COLUMNS = (("operator", "test"), ("expected", "expected"), ("nearest model", "nearest"),
               ("deviation", "dev"), ("result", "result"))


def _row(r: dict) -> dict:
    """The record plus the summary's cells: the test id (and the study's own name, if it has
    one) and PASS / FAIL (reason)."""
    named = r["name"] != r["nodeid"].rpartition("::")[2]
    return {**r, "study": r["nodeid"] + (f" [{r['name']}]" if named else ""),
            "result": "PASS" if r["passed"] else f"FAIL ({r['reason']})"}


def _op_row(r: dict) -> dict:
    """An operator gate's summary cells: the test id, its nearest model and deviation, PASS / FAIL."""
    dev = r["deviation"]
    result = ("PASS" if r["expected"] != "(record only)" else "RECORDED") if r["passed"] else f"FAIL ({r['reason']})"
    return {**r, "test": r["nodeid"], "nearest": r["nearest"] or "-",
            "dev": "-" if dev is None else dev if isinstance(dev, str) else f"{dev:.3g}", "result": result}


def _table(columns, rows) -> list[str]:
    widths = [max(len(title), *(len(str(r[key])) for r in rows)) for title, key in columns]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return ([fmt.format(*(t for t, _ in columns)).rstrip()]
            + [fmt.format(*(str(r[k]) for _, k in columns)).rstrip() for r in rows])


def _md_row(cells) -> str:
    return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"


class StudyLog:
    """Records of every study and operator gate a session ran; on an xdist controller, merged
    from the workers."""

    def __init__(self):
        self.records: list[dict] = []
        self.operators: list[dict] = []

    def add(self, record: StudyRecord) -> None:
        """Append a record.

        Parameters
        ----------
        record : StudyRecord
            One judged study (stored as its dict).
        """
        self.records.append(record.to_dict())

    def add_operator(self, record) -> None:
        """Append the record of an operator gate.

        Parameters
        ----------
        record : OperatorRecord
            One gated operator (stored as its ``to_dict()``).
        """
        self.operators.append(record.to_dict())

    def dumps(self) -> str:
        """This process's records as JSON (what an xdist worker sends to the controller)."""
        return json.dumps({"studies": self.records, "operators": self.operators}, allow_nan=False)

    def merge(self, text: str) -> None:
        """Append the records another process sent.

        Parameters
        ----------
        text : str
            The :meth:`dumps` of that process (an xdist worker).
        """
        data = json.loads(text)
        self.records.extend(data["studies"])
        self.operators.extend(data["operators"])

    def sorted(self) -> list[dict]:
        return sorted(self.records, key=lambda r: (r["nodeid"], r["name"]))

    def sorted_operators(self) -> list[dict]:
        return sorted(self.operators, key=lambda r: r["nodeid"])

    def summary_lines(self) -> list[str]:
        """A fixed-width table: study, expected, observed, PASS/FAIL."""
        rows = [_row(r) for r in self.sorted()]
        n_fail = sum(not r["passed"] for r in rows)
        return _table(_COLUMNS, rows) + [f"{len(rows)} studies, {len(rows) - n_fail} passed, {n_fail} failed"]

    def operator_lines(self) -> list[str]:
        """A fixed-width table, one line per gated operator: test id, expected, nearest model,
        deviation, PASS / FAIL / RECORDED."""
        rows = [_op_row(r) for r in self.sorted_operators()]
        n_fail = sum(not r["passed"] for r in rows)
        return _table(_OP_COLUMNS, rows) + [f"{len(rows)} operators, {len(rows) - n_fail} passed, {n_fail} failed"]

    def markdown(self) -> str:
        out = []
        if self.records or not self.operators:
            rows = [_row(r) for r in self.sorted()]
            out += ["# sphverify convergence studies", "",
                    "| study | level | expected | observed | fitted | result |",
                    "|---|---|---|---|---|---|"]
            out += [_md_row([f"`{r['study']}`", r["level"], r["expected"], r["observed"], r["fitted"], r["result"]])
                    for r in rows]
            n_fail = sum(not r["passed"] for r in rows)
            out += ["", f"{len(rows)} studies, {len(rows) - n_fail} passed, {n_fail} failed", ""]
        if self.operators:
            rows = [_op_row(r) for r in self.sorted_operators()]
            out += ["# sphverify operator gates", "",
                    "| operator | expected | nearest model | deviation | result |", "|---|---|---|---|---|"]
            out += [_md_row([f"`{r['test']}`", r["expected"], r["nearest"], r["dev"], r["result"]]) for r in rows]
            n_fail = sum(not r["passed"] for r in rows)
            out += ["", f"{len(rows)} operators, {len(rows) - n_fail} passed, {n_fail} failed", ""]
            for r in rows:
                if r["markdown"]:
                    out += [f"## `{r['test']}`", "", r["markdown"].rstrip(), ""]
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
        js.write_text(json.dumps({"studies": self.sorted(), "operators": self.sorted_operators()}, indent=2,
                                allow_nan=False) + "\n")
        md.write_text(self.markdown())
        return js, md
