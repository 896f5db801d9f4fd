"""The operator protocol through files: export the cases, read a code's results back, the same report."""
import importlib
import json
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import sphverify
from sphverify import verify_operator
from sphverify.errors import InputError
from sphverify.verification.operator_case import operator_case
from sphverify.verification.operator_check import OperatorError
from sphverify.verification.operator_files import (MANIFEST, PROTOCOL, case_name, check_cases, export_cases,
                                                   read_results)

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "my_sph_code"
KW = dict(kernel="wendland-c2", dx_over_h=0.5, h=(0.1, 0.05, 0.025))
COLUMNS = ("x", "y", "u", "v", "volume", "mass", "rho")


@pytest.fixture(scope="module")
def my_sph():
    sys.path.insert(0, str(EXAMPLE))
    try:
        return importlib.import_module("my_sph")
    finally:
        sys.path.remove(str(EXAMPLE))


def _case_from_npz(path):
    """What a code that is not Python does: rebuild the particles from the file alone."""
    with np.load(path, allow_pickle=False) as z:
        part = {p: SimpleNamespace(**{c: z[f"{p}_{c}"] for c in COLUMNS}) for p in ("fluid", "wall")}
        period = float(z["period"])
        return SimpleNamespace(**part, h=float(z["h"]), eta2=float(z["eta2"]), Uw=float(z["Uw"]),
                               wall_y=float(z["wall_plane"]), period=period if bool(z["periodic"]) else None)


def _run_code(directory, results, compute, *, write=None):
    """Run `compute(case)` on every exported case, read from its npz, and write one result file per case."""
    manifest = json.loads((Path(directory) / MANIFEST).read_text())
    results = Path(results)
    results.mkdir(exist_ok=True)
    for entry in manifest["cases"]:
        L = compute(_case_from_npz(Path(directory) / entry["npz"]))
        if write is None:
            np.savetxt(results / entry["result"], L, fmt="%.17g")
        else:
            write(results, entry, L)
    return manifest


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    d = tmp_path_factory.mktemp("cases")
    return d, export_cases(d, **KW)


@pytest.fixture(scope="module")
def asm_results(exported, my_sph, tmp_path_factory):
    d, _ = exported
    r = tmp_path_factory.mktemp("results")
    _run_code(d, r, lambda case: my_sph.laplacian(case, "asm"))
    return r


def _same_report(a, b):
    da, db = a.to_dict(), b.to_dict()
    for k in ("name", "headline"):
        da.pop(k), db.pop(k)
    assert da == db


# ----------------------------------------------------------------------------- export
def test_export_writes_every_case_of_the_verification(exported):
    d, ex = exported
    names = [case_name(f, h) for f in ("linear", "quadratic", "sine") for h in KW["h"]]
    assert list(ex.cases) == names == ["linear_h0.1", "linear_h0.05", "linear_h0.025", "quadratic_h0.1",
                                       "quadratic_h0.05", "quadratic_h0.025", "sine_h0.1", "sine_h0.05",
                                       "sine_h0.025"]
    m = json.loads((d / MANIFEST).read_text())
    assert m == json.loads(json.dumps(ex.manifest))
    assert m["sphverify"] == sphverify.__version__ and m["protocol"] == PROTOCOL
    assert "in the order of fluid.csv" in m["protocol"] and "one value per line" in m["protocol"]
    assert m["options"] == {"kernel": "wendland-c2", "dx_over_h": 0.5, "h": [0.1, 0.05, 0.025],
                            "fields": ["linear", "quadratic", "sine"], "Uw": 0.0, "eta2": 0.0, "rho0": 1.0,
                            "periodic": False, "margin": 2.0, "perturbation": 0.0, "seed": 0}
    for entry in m["cases"]:
        case = operator_case(entry["field"], kernel="wendland-c2", h=entry["h"])
        assert entry["result"] == entry["name"] + ".txt"
        assert (entry["n_fluid"], entry["n_wall"], entry["n_probe"]) == (len(case.fluid), len(case.wall),
                                                                         case.probe.size)
        assert (entry["dx"], entry["radius"], entry["period"]) == (case.dx, case.radius, 0.0)
        with np.load(d / entry["npz"], allow_pickle=False) as z:
            for p in ("fluid", "wall"):
                for c in COLUMNS:      # bit for bit the arrays verify_operator hands an operator
                    assert np.array_equal(z[f"{p}_{c}"], getattr(getattr(case, p), c)), (entry["name"], p, c)
            assert np.array_equal(z["probe"], case.probe) and z["probe"].dtype == np.int64
            assert float(z["h"]) == case.h and str(z["kernel"]) == "wendland-c2" and str(z["field"]) == entry["field"]
        for p in ("fluid", "wall"):    # the CSV copy reads back to the same doubles
            path = d / entry["csv"][p]
            assert path.read_text().splitlines()[0] == "x,y,u,v,volume,mass,rho"
            a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            for k, c in enumerate(COLUMNS):
                assert np.array_equal(a[:, k], getattr(getattr(case, p), c)), (entry["name"], p, c)
        probe = (d / entry["csv"]["probe"]).read_text().split()
        assert probe[0] == "fluid_index" and [int(v) for v in probe[1:]] == case.probe.tolist()
        scal = dict(line.split(",") for line in (d / entry["csv"]["scalars"]).read_text().split()[1:])
        assert float(scal["h"]) == case.h and float(scal["radius"]) == case.radius and scal["wall_plane"] == "0.0"


def test_a_periodic_export_records_the_period(tmp_path):
    ex = export_cases(tmp_path, kernel="wendland-c2", h=(0.1, 0.05), fields=("linear",), periodic=True, Uw=0.3)
    case = operator_case("linear", kernel="wendland-c2", h=0.1, periodic=True, Uw=0.3)
    entry = ex.manifest["cases"][0]
    assert entry["period"] == case.period > 0 and entry["Uw"] == 0.3
    with np.load(tmp_path / entry["npz"]) as z:
        assert bool(z["periodic"]) and float(z["period"]) == case.period
        assert np.array_equal(z["wall_u"], np.full(len(case.wall), 0.3))


@pytest.mark.parametrize("kwargs, message", [
    (dict(h=(0.1, -0.05)), "`h`"),
    (dict(h=(0.1,)), "`h`"),
    (dict(dx_over_h=1.5), "`dx_over_h`"),
    (dict(fields=("linear", "cubic")), "`fields`"),
    (dict(eta2=-1.0), "`eta2`"),
    (dict(margin=0.5), "`margin`"),
    (dict(kernel="gauss"), "`kernel`"),
    (dict(perturbation=1.1), "`perturbation`"),
    (dict(seed=-1), "`seed`"),
    (dict(dx_over_h=(0.5, 0.25)), "`dx_over_h`"),
])
def test_options_are_checked_before_any_file_is_written(tmp_path, kwargs, message):
    out = tmp_path / "cases"
    with pytest.raises(InputError, match=message):
        export_cases(out, **{**KW, **kwargs})
    assert not out.exists()


def test_a_field_object_that_is_no_registered_id_is_refused(tmp_path):
    from sphverify.fields.polynomial import Polynomial

    with pytest.raises(InputError, match="`fields` must be FIELDS ids"):
        export_cases(tmp_path / "x", kernel="wendland-c2", fields=(Polynomial([0.0, 1.0, 3.0]),))
    assert not (tmp_path / "x").exists()


def test_a_non_empty_directory_is_refused_unless_force(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match="not empty.*`force=True`"):
        export_cases(tmp_path, kernel="wendland-c2", h=(0.1, 0.05), fields=("linear",))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]
    export_cases(tmp_path, kernel="wendland-c2", h=(0.1, 0.05), fields=("linear",), force=True)
    assert (tmp_path / MANIFEST).is_file() and (tmp_path / "notes.txt").read_text() == "mine"
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]       # atomic writes leave nothing
    with pytest.raises(InputError, match="not a directory"):
        export_cases(tmp_path / "notes.txt", kernel="wendland-c2")


# ----------------------------------------------------------------------------- the round trip
def test_round_trip_gives_the_report_of_the_python_operator(exported, asm_results, my_sph):
    d, _ = exported
    direct = verify_operator(lambda case: my_sph.laplacian(case, "asm"), **KW)
    through = check_cases(d, asm_results)
    assert through.name == f"results in {asm_results}"
    assert through.behaves_like.label == direct.behaves_like.label == "gp-asm × mvt" and through.behaves_like.matched
    for f in ("linear", "quadratic", "sine"):
        assert repr(through.verdict(f)) == repr(direct.verdict(f))     # (nan local orders: compare the text)
        for h in KW["h"]:
            for a, b in zip(through.profile(f, h), direct.profile(f, h)):
                assert np.array_equal(a, b)            # identical numbers, not merely close
    assert through.shear_defect("linear", 0.05) == direct.shear_defect("linear", 0.05) == 0.0
    _same_report(through, direct)
    through.assert_behaves_like("gp-asm", operator="mvt")


def test_results_in_the_export_directory_and_verify_operator_results(exported, asm_results, tmp_path):
    d, _ = exported
    here = tmp_path / "here"
    export_cases(here, **KW)
    for p in asm_results.iterdir():
        (here / p.name).write_bytes(p.read_bytes())
    a = check_cases(here)                               # RESULTS defaults to DIR
    b = verify_operator(results=here)                    # the manifest gives every option
    c = verify_operator(results=str(here), kernel="wendland-c2", h=[0.1, 0.05, 0.025])   # the same, spelled out
    table = read_results(here)
    e = verify_operator(results=table, **KW)             # a mapping {(field, h): array}
    for r in (b, c, e):
        _same_report(a, r)
    assert a.name == b.name == c.name == f"results in {here}" and e.name == "results"
    assert sorted(table) == sorted((f, h) for f in ("linear", "quadratic", "sine") for h in KW["h"])


def test_a_separate_results_directory_needs_the_options(exported, asm_results):
    r = verify_operator(results=asm_results, **KW)       # no manifest there: the options as given
    assert r.behaves_like.label == "gp-asm × mvt"
    with pytest.raises(TypeError, match="`kernel`"):
        verify_operator(results=asm_results)


def test_the_other_walls_and_formats_through_files(exported, my_sph, tmp_path):
    d, _ = exported

    def npy(results, entry, L):
        np.save(results / (entry["name"] + ".npy"), L)

    def csv(results, entry, L):
        (results / (entry["name"] + ".csv")).write_text("# L u\n" + "".join(f"{float(v)!r}\n" for v in L) + "\n")

    for wall, write in (("adami", npy), ("morris", csv)):
        _run_code(d, tmp_path / wall, lambda case: my_sph.laplacian(case, wall), write=write)
        _same_report(check_cases(d, tmp_path / wall), verify_operator(lambda case: my_sph.laplacian(case, wall), **KW))


# ----------------------------------------------------------------------------- bad results
def _copy(src, dst):
    dst.mkdir()
    for p in src.iterdir():
        (dst / p.name).write_bytes(p.read_bytes())
    return dst


@pytest.mark.parametrize("damage, message", [
    (lambda r: (r / "sine_h0.05.txt").unlink(), r"missing result of case sine_h0.05 \(field 'sine', h = 0.05\)"),
    (lambda r: (r / "sine_h0.05.txt").write_text("1.0\n2.0\n"),
     r"sine_h0.05.txt' \(case sine_h0.05 \(field 'sine', h = 0.05\)\) holds shape \(2,\), expected \(418,\)"),
    (lambda r: (r / "linear_h0.1.txt").write_text("0.5\n1,2\n"), r"linear_h0.1.txt' .*line 2: '1,2' is not a number"),
    (lambda r: (r / "linear_h0.1.txt").write_text("0.5\nabc\n"), r"linear_h0.1.txt' .*line 2: 'abc' is not a number"),
    (lambda r: (r / "quadratic_h0.025.txt").write_text("nan\n" * 418),
     r"quadratic_h0.025.txt' \(case quadratic_h0.025 .* holds nan at fluid particle 0 \(x = .*\); 418 non-finite"),
    (lambda r: np.save(r / "linear_h0.1.npy", np.zeros(418)), r"case linear_h0.1 .* several result files"),
    (lambda r: (r / "linear_h0.1.txt").write_bytes(b"\xff\xfe"), r"linear_h0.1.txt' \(case linear_h0.1 .*cannot be read"),
])
def test_a_bad_result_file_is_named_with_its_case(exported, asm_results, tmp_path, damage, message):
    d, _ = exported
    r = _copy(asm_results, tmp_path / "r")
    damage(r)
    with pytest.raises(InputError, match=message):
        check_cases(d, r)


def test_a_bad_npy_is_named(exported, asm_results, tmp_path):
    d, _ = exported
    r = _copy(asm_results, tmp_path / "r")
    (r / "linear_h0.1.txt").unlink()
    np.save(r / "linear_h0.1.npy", np.zeros((418, 2)))
    with pytest.raises(OperatorError, match=r"linear_h0.1.npy' \(case linear_h0.1 .*shape \(418, 2\)"):
        check_cases(d, r)
    (r / "linear_h0.1.npy").write_bytes(b"not an npy")
    with pytest.raises(InputError, match=r"linear_h0.1.npy' .*not a readable .npy"):
        check_cases(d, r)


def test_mismatched_options_are_refused(exported, asm_results, tmp_path):
    d, _ = exported
    here = _copy(asm_results, tmp_path / "here")
    for p in d.iterdir():
        if p.is_file():
            (here / p.name).write_bytes(p.read_bytes())
    with pytest.raises(InputError, match=r"`h` = \(0.2, 0.1\) differs from \[0.1, 0.05, 0.025\]"):
        verify_operator(results=here, h=(0.2, 0.1))
    with pytest.raises(InputError, match="`kernel` = 'gaussian' differs"):
        verify_operator(results=here, kernel="gaussian")
    with pytest.raises(InputError, match="`Uw` = 0.5 differs"):
        verify_operator(results=here, Uw=0.5)
    with pytest.raises(InputError, match="`h` = 'abc' differs"):
        verify_operator(results=here, h="abc")
    with pytest.raises(InputError, match="`fields` = \\('sine',\\) differs"):
        verify_operator(results=here, fields=("sine",))
    with pytest.raises(TypeError, match="either `operator` or `results`"):
        verify_operator(lambda case: None, results=here)


def test_cases_that_are_not_todays_are_refused(exported, tmp_path):
    d, _ = exported
    other = tmp_path / "other"
    export_cases(other, **KW)
    m = json.loads((other / MANIFEST).read_text())
    m["cases"][0]["n_fluid"] += 1
    (other / MANIFEST).write_text(json.dumps(m))
    with pytest.raises(InputError, match="case linear_h0.1 .*particle counts differ"):
        check_cases(other)
    m["cases"][0]["n_fluid"] -= 1
    (other / MANIFEST).write_text(json.dumps(m))
    with np.load(other / "sine_h0.05.npz") as z:
        arrays = dict(z)
    arrays["fluid_u"] = arrays["fluid_u"] * (1 + 1e-9)
    np.savez(other / "sine_h0.05.npz", **arrays)
    with pytest.raises(InputError, match="case sine_h0.05 .*fluid_u .*differs"):
        check_cases(other)
    (other / MANIFEST).write_text("{")
    with pytest.raises(InputError, match="cannot be read as JSON"):
        check_cases(other)
    (other / MANIFEST).write_text(json.dumps({"format": "other"}))
    with pytest.raises(InputError, match="not a manifest of format"):
        check_cases(other)
    with pytest.raises(InputError, match="no manifest.json"):
        check_cases(tmp_path)


def test_a_mapping_of_results_is_checked(my_sph):
    kw = dict(kernel="wendland-c2", h=(0.1, 0.05), fields=("linear",))
    good = {("linear", h): my_sph.laplacian(operator_case("linear", kernel="wendland-c2", h=h), "asm")
            for h in kw["h"]}
    _same_report(verify_operator(results=good, **kw),
                 verify_operator(lambda case: my_sph.laplacian(case, "asm"), **kw))
    with pytest.raises(InputError, match=r"no entry for field 'linear', h = 0.05"):
        verify_operator(results={("linear", 0.1): good[("linear", 0.1)]}, **kw)
    with pytest.raises(InputError, match=r"key \('sine', 0.1\) is no case"):
        verify_operator(results={**good, ("sine", 0.1): good[("linear", 0.1)]}, **kw)
    with pytest.raises(OperatorError, match=r"`results`\[\(.linear., 0.05\)\] .* holds shape \(3,\)"):
        verify_operator(results={**good, ("linear", 0.05): [1.0, 2.0, 3.0]}, **kw)
    bad = good[("linear", 0.1)].copy()
    bad[7] = np.inf
    with pytest.raises(OperatorError, match=r"holds inf at fluid particle 7 \(x = "):
        verify_operator(results={**good, ("linear", 0.1): bad}, **kw)
    with pytest.raises(OperatorError, match="holds an array of dtype <U1, expected real numbers"):
        verify_operator(results={**good, ("linear", 0.1): ["a"] * 418}, **kw)
    with pytest.raises(TypeError, match="`results` must be a directory or a mapping"):
        verify_operator(results=42, **kw)
