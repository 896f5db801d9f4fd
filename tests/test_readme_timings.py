"""The README's speed figures against the committed benchmark files they quote.

Timings are never asserted against the machine (the house rule); what is checked is that the
README prints what the committed file holds: ``docs/results/bench-h002.json`` (pytest-benchmark,
``tests/benchmarks/test_solver_bench.py`` and ``test_pysph_bench.py``, mean of the rounds) and
``docs/results/scale.json`` (``tests/benchmarks/scale_ladder.py``, loop time of one run).
"""
import json
import re

import _readme

RESULTS = _readme.ROOT / "docs" / "results"


def _mean(bench, name):
    found = [b["stats"]["mean"] for b in bench["benchmarks"] if b["fullname"].endswith(name)]
    assert len(found) == 1, name
    return found[0]


def test_twenty_step_times_and_ratios_are_the_committed_benchmark_means():
    text = _readme.sentence("20 steps take ")
    assert "`docs/results/bench-h002.json`" in text
    bench = json.loads((RESULTS / "bench-h002.json").read_text())
    rows = _mean(bench, "test_solver_bench.py::test_bench_twenty_steps_rows[gp-asm]")
    particles = _mean(bench, "test_solver_bench.py::test_bench_twenty_steps[gp-asm]")
    pysph = _mean(bench, "test_pysph_bench.py::test_bench_pysph_twenty_steps")
    (ms_rows,) = _readme.after("20 steps take ", text)
    (ms_particles,) = _readme.after("with the row solver, ", text)
    (x_particles,) = _readme.after("with the particle solver (", text)
    (s_pysph,) = _readme.after("and ", text.split("with the particle solver", 1)[1])
    (x_pysph,) = _readme.after("with PySPH 1.0b2 (", text)
    _readme.assert_as_printed(rows * 1e3, ms_rows, "row solver, ms")
    _readme.assert_as_printed(particles * 1e3, ms_particles, "particle solver, ms")
    _readme.assert_as_printed(pysph, s_pysph, "PySPH, s")
    _readme.assert_as_printed(particles / rows, x_particles, "particles / rows")
    _readme.assert_as_printed(pysph / rows, x_pysph, "PySPH / rows")


def test_h0005_loop_time_is_the_committed_scale_ladder():
    text = _readme.sentence("320,000 steps")
    assert "`docs/results/scale.json`" in text and "scale_ladder.py" in text
    runs = [r for r in json.loads((RESULTS / "scale.json").read_text())
            if r["solver"] == "rows" and r["h"] == 0.005 and r["steps"] == 320000]
    assert runs
    lo, hi = (float(x) for x in re.search(r"(\d+)–(\d+) s \(loop alone", text).groups())
    loops = [r["loop_seconds"] for r in runs]
    assert round(min(loops)) == lo and round(max(loops)) == hi, loops
    lo, hi = (float(x) for x in re.search(r"whole call (\d+)–(\d+) s", text).groups())
    calls = [r["total_seconds"] for r in runs]
    assert round(min(calls)) == lo and round(max(calls)) == hi, calls
