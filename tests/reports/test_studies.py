"""A new family of cases plugs in as one more study; progress bars; failed-case exit status."""
import pytest

from sphverify.reports import cases, reproduce as rp, studies
from sphverify.reports.cases import Case, CaseKind
from sphverify.reports.claims import AGREES, DISAGREES, Claim, Outcome
from sphverify.cli import main

LADDER = (0.1, 0.05)  # the ladder of the `base_report` fixture (conftest.py)


def _toy(p):
    return {"square": p["x"] ** 2}


def _toy_cases(plan):
    return [Case.make("toy-square", x=float(h)) for h in plan.ladder]


def _toy_decide(get, plan):
    values = [get(c)["square"] for c in _toy_cases(plan)]
    return Outcome(AGREES if values == [h * h for h in plan.ladder] else DISAGREES,
                   f"squares {values}")


TOY_CLAIM = Claim("toy-squares", "Squares are squares.", lambda: "exact equality", "toy",
                  "", _toy_cases, _toy_decide, "none")


@pytest.fixture
def toy_studies(monkeypatch):
    monkeypatch.setitem(cases.CASE_KINDS, "toy-square", CaseKind("toy-square", _toy))
    toy = studies.Study("toy", lambda: True, "", _toy_cases, (TOY_CLAIM,), ())
    off = studies.Study("toy-off", lambda: False, "toy backend not installed", _toy_cases,
                        (Claim("toy-off", "Never decided.", lambda: "-", "toy", "",
                               _toy_cases, _toy_decide),), ())
    monkeypatch.setattr(rp, "STUDIES", rp.STUDIES + (toy, off))
    return toy


def test_a_new_study_is_run_cached_and_reported(toy_studies, report_copy):
    result = rp.reproduce(report_copy, ladder=LADDER, solver=False)
    assert len(result.run.computed) == len(LADDER)  # only the toy cases are new
    assert result.outcomes["toy-squares"].status == "agrees"
    outcome = result.outcomes["toy-off"]
    assert (outcome.status, outcome.measured) == ("not run", "not run (toy backend not installed)")
    md = (report_copy / "report.md").read_text()
    assert "| Squares are squares. | none | exact equality | squares [0.010000000000000002, " \
           "0.0025000000000000005] | **agrees** |" in md
    assert "Never decided." in md and "**not run**" in md


def test_progress_bar_is_shown_when_asked(report_copy, capsys):
    rp.reproduce(report_copy, ladder=LADDER, solver=False, force=True, progress=True)
    assert "sphverify reproduce (quick)" in capsys.readouterr().err


def test_a_failed_case_makes_the_command_exit_1(report_copy, monkeypatch, capsys):
    import json

    key = json.loads((report_copy / "results.json").read_text())["cases"][0]["key"]
    (report_copy / "results" / f"{key}.json").unlink()

    def broken(case):
        raise RuntimeError("no luck")

    monkeypatch.setattr(cases, "compute_case", broken)
    status = main(["reproduce", "--out", str(report_copy), "--ladder", "0.1", "0.05",
                   "--skip-solver"])
    assert status == 1
    assert f"case {key} failed: RuntimeError: no luck" in capsys.readouterr().err
