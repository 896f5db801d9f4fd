"""``reproduce`` end to end on a tiny ladder: files, verdicts, cache, interruption."""
import base64
import json
import re

import matplotlib.pyplot as plt
import pytest

from sphverify.reports import claims, reproduce as rp
from sphverify.reports.cases import profile_case
from sphverify.reports.reproduce import CLAIMS, reproduce

LADDER = (0.1, 0.05)  # the ladder of the `base_report` fixture (conftest.py)

FIGURES = ["laplacian_linear_gp-u0m.png", "laplacian_linear_gp-asm.png",
           "laplacian_linear_takeda.png", "laplacian_quadratic_gp-asm.png",
           "laplacian_quadratic_gp-u0m.png", "laplacian_quadratic_takeda.png",
           "error_norms.png", "takeda.png"]
CONTINUOUS = [c.id for c in CLAIMS if c.level == "continuous"]
SOLVER = [c.id for c in CLAIMS if c.level == "solver"]
N_CASES = (2 * 3 * 2 + 2 * 2) * len(LADDER)  # profiles + slip cases per h


def _verdict_rows(md):
    """(statement, verdict) of each claims-table row of report.md."""
    rows = re.findall(r"^\| (.+?) \| .* \| \*\*(agrees|disagrees|not run)\*\* \|$", md, re.M)
    return dict(rows)


def test_every_figure_file_is_a_png_and_embedded_in_the_html(base_report):
    out, result = base_report
    html = (out / "report.html").read_text()
    for name in FIGURES:
        data = (out / "figures" / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name
        assert base64.b64encode(data).decode() in html, name
    assert "<img" in html and "src='figures/" not in html  # self-contained
    assert sorted(p.name for p in result.figures) == sorted(FIGURES)
    assert plt.get_fignums() == []


def test_every_claim_has_a_verdict_row(base_report):
    out, result = base_report
    rows = _verdict_rows((out / "report.md").read_text())
    assert len(rows) == len(CLAIMS)
    for c in CLAIMS:
        assert c.statement in rows
    # the paper's continuous claims hold; the solver is not run here, and never "agrees" then
    assert [result.outcomes[i].status for i in CONTINUOUS] == ["agrees"] * len(CONTINUOUS)
    for i in SOLVER:
        assert result.outcomes[i].status == "not run"
        assert result.outcomes[i].measured.startswith("not run (solver")
        assert rows[next(c.statement for c in CLAIMS if c.id == i)] == "not run"


def test_report_lists_settings_versions_and_timings(base_report):
    out, result = base_report
    md = (out / "report.md").read_text()
    for word in ("## Settings", "## Versions", "## Timings per case", "numba", "scipy",
                 "0.1, 0.05", "gaussian3"):
        assert word in md
    assert md.count("| computed |") == N_CASES


def test_raw_results_index_points_to_every_case_file(base_report):
    out, result = base_report
    index = json.loads((out / "results.json").read_text())
    assert len(index["cases"]) == N_CASES
    for entry in index["cases"]:
        record = json.loads((out / entry["file"]).read_text())
        assert record["case"]["params"] == entry["params"]
        assert entry["seconds"] > 0
    stored = json.loads((out / "claims.json").read_text())
    assert {c["id"]: c["status"] for c in stored["claims"]} == \
        {k: o.status for k, o in result.outcomes.items()}


def test_measured_numbers_come_from_the_stored_results(base_report):
    out, result = base_report
    # U0M linear wall value of MVT, gaussian3: h L(0) = 1.1292764878 (README, closed form)
    assert "h·L(0) = 1.129276" in result.outcomes["linear-u0m-singular"].measured
    exp = result.outcomes["linear-u0m-singular"].values["exponent"]
    assert exp["mvt"] == pytest.approx(1.0, abs=1e-6) and exp["mcgvt"] == pytest.approx(1.0, abs=1e-6)


def test_a_changed_threshold_flips_the_verdict_in_the_report(report_copy, monkeypatch,
                                                              count_computed):
    monkeypatch.setitem(claims.QUADRATIC_WALL_VALUES, "gp-asm", 1.0)  # the exact value, not ASM's
    result = reproduce(report_copy, ladder=LADDER, solver=False)
    assert count_computed == []  # decided from the cache alone
    assert result.outcomes["quadratic-wall-values"].status == "disagrees"
    assert result.outcomes["linear-u0m-singular"].status == "agrees"
    rows = _verdict_rows((report_copy / "report.md").read_text())
    statement = next(c.statement for c in CLAIMS if c.id == "quadratic-wall-values")
    assert rows[statement] == "disagrees"
    assert "L(0) − 1 / 0.5 / 0.5" in (report_copy / "report.md").read_text()


def test_a_changed_measurement_flips_the_verdict(report_copy):
    case = profile_case("linear", "takeda", "mvt", 0.05, points=rp.LEVELS["quick"].points)
    path = report_copy / "results" / f"{case.key}.json"
    record = json.loads(path.read_text())
    record["result"]["value"][3] = 1e-6  # Takeda no longer exact on the linear field
    path.write_text(json.dumps(record))
    result = reproduce(report_copy, ladder=LADDER, solver=False)
    outcome = result.outcomes["linear-asm-takeda-exact"]
    assert outcome.status == "disagrees"
    assert "takeda/mvt, h = 0.05" in outcome.measured
    assert outcome.values["max_h_times_L"] == pytest.approx(5e-8)


def test_rerun_skips_cached_cases_and_force_recomputes(report_copy, count_computed):
    result = reproduce(report_copy, ladder=LADDER, solver=False)
    assert count_computed == [] and len(result.run.cached) == N_CASES
    assert "| cached |" in (report_copy / "report.md").read_text()
    result = reproduce(report_copy, ladder=LADDER, solver=False, force=True)
    assert len(count_computed) == N_CASES and len(result.run.computed) == N_CASES
    # a new h computes only the new cases
    count_computed.clear()
    reproduce(report_copy, ladder=LADDER + (0.025,), solver=False)
    assert len(count_computed) == N_CASES // len(LADDER)


def test_a_new_version_does_not_reuse_the_cache(report_copy, monkeypatch, count_computed):
    import sphverify

    monkeypatch.setattr(sphverify, "__version__", "0.1.0+other")
    reproduce(report_copy, ladder=LADDER, solver=False)
    assert len(count_computed) == N_CASES


def test_an_interrupted_run_keeps_the_finished_cases(tmp_path, monkeypatch):
    from sphverify.reports import cases

    real, done, k = cases.compute_case, [], 5

    def interrupted(case):
        if len(done) == k:
            raise KeyboardInterrupt
        done.append(case.key)
        return real(case)

    monkeypatch.setattr(cases, "compute_case", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reproduce(tmp_path / "rep", ladder=LADDER, solver=False)
    files = sorted((tmp_path / "rep" / "results").glob("*.json"))
    assert sorted(f.stem for f in files) == sorted(done)
    assert not list((tmp_path / "rep" / "results").glob(".*"))  # no temporaries left behind
    for f in files:
        json.loads(f.read_text())  # complete files only

    monkeypatch.setattr(cases, "compute_case", real)
    result = reproduce(tmp_path / "rep", ladder=LADDER, solver=False)
    assert len(result.run.cached) == k and len(result.run.computed) == N_CASES - k


def test_redraw_recomputes_nothing_and_needs_results(report_copy, count_computed):
    (report_copy / "figures" / "takeda.png").unlink()
    result = rp.reproduce(report_copy, ladder=LADDER, solver=False, redraw=True)
    assert count_computed == [] and (report_copy / "figures" / "takeda.png").exists()
    assert result.outcomes["linear-u0m-singular"].status == "agrees"
    with pytest.raises(rp.InputError, match="no stored result"):
        rp.reproduce(report_copy, ladder=(0.2, 0.1), solver=False, redraw=True)


def test_progress_bars_are_quiet_off_a_terminal(report_copy, capsys):
    reproduce(report_copy, ladder=LADDER, solver=False, force=True)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_a_failing_case_is_reported_failed_and_not_cached(report_copy, monkeypatch):
    from sphverify.reports import cases

    real = cases.compute_case
    bad = profile_case("quadratic", "gp-u0m", "mcgvt", 0.05, points=rp.LEVELS["quick"].points)
    (report_copy / "results" / f"{bad.key}.json").unlink()

    def failing(case):
        if case == bad:
            raise FloatingPointError("boom")
        return real(case)

    monkeypatch.setattr(cases, "compute_case", failing)
    result = reproduce(report_copy, ladder=LADDER, solver=False)
    assert result.run.failed == {bad.key: "FloatingPointError: boom"}
    outcome = result.outcomes["quadratic-wall-values"]
    assert outcome.status == "failed" and "case failed: FloatingPointError: boom" in outcome.measured
    assert not (report_copy / "results" / f"{bad.key}.json").exists()
    # the report names the failed case, with its error and traceback
    md = (report_copy / "report.md").read_text()
    assert "## Failed cases" in md and f"`{bad.key}`: FloatingPointError: boom" in md
    assert "Traceback (most recent call last)" in md and "**failed**" in md
    assert "FloatingPointError: boom" in (report_copy / "report.html").read_text()
