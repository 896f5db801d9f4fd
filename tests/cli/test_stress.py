"""``sphverify stress`` at its tiny level: files, consistency of JSON / Markdown / figures, the cache."""
import itertools
import json

import pytest

from sphverify.cli import main
from sphverify.experiments.stress_run import STRESS_LEVELS

PNG = b"\x89PNG\r\n\x1a\n"


def _grid_size(grid):
    return len(list(itertools.product(grid["scenes"], grid["walls"], grid["operators"], grid["kernels"],
                                      grid["hs"], grid["dx_over_hs"])))


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("stress") / "st"
    assert main(["stress", "--level", "tiny", "--out", str(out)]) == 0
    return out


def test_files_exist_and_maps_have_every_case(tiny):
    data = json.loads((tiny / "stress.json").read_text())
    assert data["level"] == "tiny"
    for solver in ("rows", "particles"):
        cases = data["stability"][solver]["cases"]
        assert len(cases) == _grid_size(STRESS_LEVELS["tiny"]["maps"][solver])
        # the incremental file of the map holds the same cases
        assert json.loads((tiny / "stability" / f"{solver}.json").read_text()) == data["stability"][solver]
        assert (tiny / "figures" / f"stability_{solver}.png").read_bytes()[:8] == PNG


def test_records_agree_with_their_trials(tiny):
    # C_max is the largest stable trial, the bracket's top the smallest unstable one above it
    data = json.loads((tiny / "stress.json").read_text())
    for m in data["stability"].values():
        for rec in m["cases"].values():
            stable = [t["C"] for t in rec["trials"] if t["stable"]]
            unstable = [t["C"] for t in rec["trials"] if not t["stable"]]
            assert rec["c_max"] == max(stable)
            assert rec["bracket"][1] == min(c for c in unstable if c > rec["c_max"])
            est = rec["von_neumann"]["all_kx" if rec["solver"] == "particles" else "rows"]
            assert rec["estimate"] == est
            assert rec["measured_over_estimate"] == pytest.approx(rec["c_max"] / est, rel=1e-12)


def test_markdown_has_one_row_per_case_with_the_json_values(tiny):
    data = json.loads((tiny / "stress.json").read_text())
    md = (tiny / "stress.md").read_text()
    for m in data["stability"].values():
        for rec in m["cases"].values():
            lines = [ln for ln in md.splitlines()
                     if ln.startswith(f"| {rec['scene']} | {rec['wall']} | {rec['operator']} | {rec['kernel']} |")
                     and f"| {rec['c_max']:.4f} |" in ln and f"| {rec['estimate']:.4f} |" in ln]
            assert len(lines) >= 1
    assert "![stability_rows](figures/stability_rows.png)" in md


def test_disorder_studies_are_drawn(tiny):
    # nothing inside sphverify is optional: the studies always run (a failure raises, see below)
    data = json.loads((tiny / "stress.json").read_text())
    for name in ("disorder", "few_neighbours"):
        assert "error" not in data[name], data[name].get("error")
        assert len(data[name]["rows"]) > 0
        assert (tiny / "figures" / f"{name}.png").read_bytes()[:8] == PNG


def test_rerun_uses_the_finished_cases(tiny, tmp_path, monkeypatch):
    import shutil

    import importlib

    sm = importlib.import_module("sphverify.experiments.stability_map")

    out = tmp_path / "again"
    shutil.copytree(tiny, out)

    def no_runs(*a, **k):
        raise AssertionError("a finished case was recomputed")

    monkeypatch.setattr(sm, "stable_run", no_runs)
    assert main(["stress", "--level", "tiny", "--out", str(out), "--skip-disorder"]) == 0
    old = json.loads((tiny / "stress.json").read_text())["stability"]
    assert json.loads((out / "stress.json").read_text())["stability"] == old


def test_a_failing_study_raises_after_the_maps_are_written(tiny, tmp_path, monkeypatch):
    # no "not run" row: the study's own error propagates with its traceback; the finished maps are kept
    import shutil

    from sphverify.experiments import stress_run
    from sphverify.reports.stress import stress_report

    out = tmp_path / "failing"
    shutil.copytree(tiny, out)
    (out / "stress.json").unlink()

    def broken(**kwargs):
        raise RuntimeError("a bug in the study")

    monkeypatch.setattr(stress_run, "few_neighbours_study", broken)
    with pytest.raises(RuntimeError, match="a bug in the study"):
        stress_report(out, level="tiny")
    for solver in ("rows", "particles"):
        assert json.loads((out / "stability" / f"{solver}.json").read_text()) == \
            json.loads((tiny / "stability" / f"{solver}.json").read_text())
    assert not (out / "stress.json").exists()


def test_unwritable_out_is_an_input_error(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["stress", "--level", "tiny", "--out", str(blocker / "sub")]) == 2
    assert "--out" in capsys.readouterr().err


def test_reproduce_stability_entry_uses_a_stress_run_in_the_same_directory(tiny, tmp_path):
    from sphverify.reports.stress import reproduce_stability_entry

    bare = tmp_path / "bare"
    (bare / "figures").mkdir(parents=True)
    file, title, caption = reproduce_stability_entry(bare, bare / "figures")
    assert file == "figures/stability.png" and (bare / file).read_bytes()[:8] == PNG
    assert "Stability" in title and "stress --out" in caption
    # the tiny stress run measured gp-asm/MVT at dx/h = 1: ask for that lattice
    file, _, caption = reproduce_stability_entry(tiny, tiny / "figures", dx_over_h=1.0)
    assert "Measured limits (orange)" in caption
