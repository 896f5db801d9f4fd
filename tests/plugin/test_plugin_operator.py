"""The operator gate end to end: @pytest.mark.sph_operator, the sph_verify fixture, bad
arguments, the terminal summary, --sph-report, JUnit XML properties and pytest-xdist."""
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

# pytester's in-process runs restore sys.modules afterwards, and numpy.fft / scipy's C extensions
# cannot be loaded twice in a process: import what a marked test loads before the first run.
import sphverify  # noqa: E402
import sphverify.verification._operator_gate  # noqa: F401,E402

pytest_plugins = ["pytester"]

# The "user's" operators: sphverify's own reference (probes only: fast) and a broken variant.
OPERATORS = '''
import math
import numpy as np
import pytest
from sphverify.verification.operator_check import ReferenceOperator

OPTS = dict(kernel="wendland-c2", dx_over_h=0.5, h=(0.1, 0.05, 0.025))
ASM = ReferenceOperator("gp-asm", "mvt", probes_only=True)
NO_WALL = ReferenceOperator("truncated", "mvt", probes_only=True)


@pytest.mark.sph_operator(behaves_like="gp-asm", operator="mvt", verdicts={"linear": ("converges", math.inf)}, **OPTS)
def test_asm_ghosts():
    return ASM


@pytest.mark.sph_operator(behaves_like="gp-asm", operator="mvt", **OPTS)
def test_forgot_the_wall():
    return NO_WALL


@pytest.mark.sph_operator(behaves_like=None, **OPTS)
def test_record_only():
    return NO_WALL
'''


@pytest.fixture
def gated(pytester):
    pytester.makepyfile(test_ops=OPERATORS)
    return pytester


def test_gate_passes_and_fails_with_the_table_naming_the_nearest_model(gated):
    result = gated.runpytest()
    result.assert_outcomes(passed=2, failed=1)
    result.stdout.fnmatch_lines([
        "sphverify: test_ops.py::test_forgot_the_wall: nearest model truncated × mvt, deviation 0*",
        "sphverify: *does not behave like gp-asm × mvt: deviation from gp-asm × mvt is * > tol = 1e-10",
        "",
        "[[]!!] *: behaves like truncated × mvt, deviation 0; fluid operator MVT*",
        "*model*deviation*note",
        "*truncated × mvt*0.00e+00*nearest",
        "*gp-asm × mvt*",
        "*field*h*first-row err*verdict (first row)",
        "*note: NO WALL TERM*",
    ])


def test_terminal_summary_lists_every_gated_operator(gated):
    result = gated.runpytest()
    result.stdout.fnmatch_lines([
        "*= sphverify operator gates =*",
        "operator*expected*nearest model*deviation*result",
        "test_ops.py::test_asm_ghosts  *gp-asm × mvt; linear: converges inf*gp-asm × mvt*0*PASS",
        "test_ops.py::test_forgot_the_wall*gp-asm × mvt*truncated × mvt*0*FAIL (not gp-asm × mvt)",
        "test_ops.py::test_record_only*(record only)*truncated × mvt*0*RECORDED",
        "3 operators, 2 passed, 1 failed",
    ])
    assert "sphverify convergence studies" not in result.stdout.str()


def test_verdict_mismatch_fails_with_the_verdict_table(pytester):
    pytester.makepyfile("""
        import pytest
        from sphverify.verification.operator_check import ReferenceOperator

        @pytest.mark.sph_operator(behaves_like="gp-u0m", kernel="wendland-c2", h=(0.1, 0.05, 0.025),
                                  verdicts={"linear": "converges"})
        def test_u0m():
            return ReferenceOperator("gp-u0m", "mvt", probes_only=True)
    """)
    result = pytester.runpytest()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*field linear: it diverges, expected converges*", "*h*error*local order*"])


def test_an_operator_returning_nu_times_L_fails_naming_the_factor(pytester):
    pytester.makepyfile("""
        import pytest
        from sphverify.verification.operator_check import ReferenceOperator

        ASM = ReferenceOperator("gp-asm", "mvt", probes_only=True)

        @pytest.mark.sph_operator(behaves_like="gp-asm", kernel="wendland-c2", h=(0.1, 0.05, 0.025))
        def test_nu_L():
            return lambda case: 0.01 * ASM(case)
    """)
    result = pytester.runpytest()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(
        ["*does not behave like gp-asm: it returns c·L with c = 0.01 (if c is your ν, return L)*"])


def test_report_is_written_beside_the_studies(gated):
    gated.makepyfile(test_conv="""
        import pytest
        from sphverify.verification.study import ConvergenceStudy

        @pytest.mark.convergence(order=2, tol=0.1)
        def test_second_order():
            return ConvergenceStudy([0.1, 0.05, 0.025], errors=[0.01, 0.0025, 0.000625])
    """)
    result = gated.runpytest("--sph-report", "out/rep")
    result.assert_outcomes(passed=3, failed=1)
    result.stdout.fnmatch_lines(["sphverify report: out/rep.json and out/rep.md"])
    data = json.loads((gated.path / "out" / "rep.json").read_text())
    assert [s["nodeid"] for s in data["studies"]] == ["test_conv.py::test_second_order"]
    ops = {o["nodeid"].split("::")[1]: o for o in data["operators"]}
    assert sorted(ops) == ["test_asm_ghosts", "test_forgot_the_wall", "test_record_only"]
    asm = ops["test_asm_ghosts"]
    assert asm["passed"] and asm["nearest"] == "gp-asm × mvt" and asm["deviation"] == 0.0
    assert asm["report"]["kernel"] == "wendland-c2" and asm["report"]["h"] == [0.1, 0.05, 0.025]
    assert ops["test_forgot_the_wall"]["reason"] == "not gp-asm × mvt"
    md = (gated.path / "out" / "rep.md").read_text().splitlines()
    assert "# sphverify convergence studies" in md and "# sphverify operator gates" in md
    assert "| operator | expected | nearest model | deviation | result |" in md
    assert any(line.startswith("| `test_ops.py::test_forgot_the_wall` |") and "FAIL (not gp-asm × mvt)" in line
               for line in md)
    assert "## `test_ops.py::test_asm_ghosts`" in md      # each operator's own report follows


def test_results_reach_junit_xml_as_properties(gated):
    gated.runpytest("--junitxml=junit.xml")
    root = ET.parse(gated.path / "junit.xml").getroot()
    props = {c.get("name"): {p.get("name"): p.get("value") for p in c.iter("property")}
             for c in root.iter("testcase")}
    assert props["test_asm_ghosts"]["sphverify_operator_passed"] == "True"
    assert props["test_asm_ghosts"]["sphverify_operator_nearest"] == "gp-asm × mvt"
    assert float(props["test_asm_ghosts"]["sphverify_operator_deviation"]) == 0.0
    assert props["test_forgot_the_wall"]["sphverify_operator_passed"] == "False"
    assert props["test_forgot_the_wall"]["sphverify_operator_expected"] == "gp-asm × mvt"


def test_fixture_returns_the_report_and_records_it(pytester):
    pytester.makepyfile("""
        from sphverify.verification.operator_check import ReferenceOperator

        def test_asm(sph_verify):
            report = sph_verify(ReferenceOperator("gp-asm", "mvt", probes_only=True), kernel="wendland-c2",
                                h=(0.1, 0.05, 0.025), behaves_like="gp-asm")
            assert report.behaves_like.label == "gp-asm × mvt"
            assert abs(report.shear_defect("linear", 0.05)) < 1e-12

        def test_u0m_is_not_asm(sph_verify):
            sph_verify(ReferenceOperator("gp-u0m", "mvt", probes_only=True), kernel="wendland-c2",
                       h=(0.1, 0.05, 0.025), behaves_like="gp-asm")
    """)
    result = pytester.runpytest()
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines([
        "*nearest model gp-u0m × mvt*",
        "*= sphverify operator gates =*",
        "test_fixture_returns_the_report_and_records_it.py::test_asm*gp-asm*gp-asm × mvt*PASS",
        "*::test_u0m_is_not_asm*gp-asm*gp-u0m × mvt*FAIL (not gp-asm)",
    ])


BAD = [
    ("behaves_lik='gp-asm', kernel='wendland-c2'",
     "*bad @pytest.mark.sph_operator: unknown @pytest.mark.sph_operator argument(s) behaves_lik; "
     "valid: behaves_like, operator*"),
    ("behaves_like='gp-asm'", "*bad @pytest.mark.sph_operator: @pytest.mark.sph_operator needs `kernel`*"),
    ("behaves_like='gp-asn', kernel='wendland-c2'", "*unknown wall 'gp-asn' for `behaves_like`; valid: gp-asm*"),
    ("kernel='wendland-c2', verdicts={'linear': 'convergs'}",
     "*unknown behaviour 'convergs' for `verdicts[[]'linear'[]]`; valid: *"),
    ("kernel='no-such-kernel'", "*bad @pytest.mark.sph_operator: *no-such-kernel*"),
    ("kernel='wendland-c2', h=(0.1,)", "*bad @pytest.mark.sph_operator: *`h`*"),
]


@pytest.mark.parametrize("args, message", BAD)
def test_bad_marker_arguments_fail_naming_the_key(pytester, args, message):
    pytester.makepyfile(f"""
        import pytest
        from sphverify.verification.operator_check import ReferenceOperator

        @pytest.mark.sph_operator({args})
        def test_bad():
            return ReferenceOperator("gp-asm", "mvt", probes_only=True)
    """)
    result = pytester.runpytest()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines([message])


def test_marked_test_must_return_a_callable(pytester):
    pytester.makepyfile("""
        import pytest

        @pytest.mark.sph_operator(behaves_like="gp-asm", kernel="wendland-c2")
        def test_forgot_return():
            pass
    """)
    result = pytester.runpytest()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*marked @pytest.mark.sph_operator but returned NoneType; return your operator*"])


def test_an_operator_that_raises_fails_with_its_traceback(pytester):
    pytester.makepyfile("""
        import pytest

        def broken(case):
            raise ZeroDivisionError("my bug")

        @pytest.mark.sph_operator(behaves_like="gp-asm", kernel="wendland-c2", h=(0.1, 0.05))
        def test_broken():
            return broken
    """)
    result = pytester.runpytest()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*the operator failed*", "*ZeroDivisionError: my bug*",
                                 "*::test_broken*gp-asm*-*-*FAIL (operator error)"])


@pytest.fixture
def this_checkout(monkeypatch):
    """A subprocess imports this checkout's sphverify (and its plugin), not an installed one."""
    root = Path(sphverify.__file__).resolve().parents[1]
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")])))


def test_plugin_does_not_load_numba_until_a_marked_test_runs(pytester, this_checkout):
    pytester.makepyfile("""
        import sys

        def test_plain():
            assert "numba" not in sys.modules and "sphverify.verification.operator_check" not in sys.modules
    """)
    pytester.runpytest_subprocess("-p", "no:xdist").assert_outcomes(passed=1)


def test_two_workers_report_every_gate(gated, this_checkout):
    pytest.importorskip("xdist")
    result = gated.runpytest_subprocess("-n", "2", "--sph-report", "rep")
    result.assert_outcomes(passed=2, failed=1)
    result.stdout.fnmatch_lines(["*= sphverify operator gates =*", "3 operators, 2 passed, 1 failed"])
    ops = json.loads((gated.path / "rep.json").read_text())["operators"]
    assert sorted(o["nodeid"].split("::")[1] for o in ops) == ["test_asm_ghosts", "test_forgot_the_wall",
                                                               "test_record_only"]
