"""Case identity (hashing) and the atomic per-case store."""
import json
import os

import pytest

import sphverify
from sphverify import InputError
from sphverify.reports.cases import Case, LEVELS, continuous_cases, profile_case
from sphverify._io import atomic_write_text, check_writable
from sphverify.reports.store import ResultStore


def test_key_is_independent_of_argument_order_and_depends_on_every_parameter():
    a = Case.make("laplacian-profile", field="linear", h=0.1)
    assert a.key == Case.make("laplacian-profile", h=0.1, field="linear").key
    assert a.key != Case.make("laplacian-profile", field="linear", h=0.05).key
    assert a.key != Case.make("laplacian-profile", field="quadratic", h=0.1).key
    assert a.key != Case.make("channel-run", field="linear", h=0.1).key
    # an h computed as 0.2 / 2 hashes as the literal 0.1
    assert profile_case("linear", "gp-u0m", "mvt", 0.2 / 2).key == \
        profile_case("linear", "gp-u0m", "mvt", 0.1).key


def test_key_depends_on_the_sphverify_version(monkeypatch):
    case = profile_case("linear", "gp-u0m", "mvt", 0.1)
    before = case.key
    monkeypatch.setattr(sphverify, "__version__", "9.9.9")
    assert case.key != before and case.identity()["version"] == "9.9.9"


def test_keys_are_distinct_across_a_level():
    groups = continuous_cases(LEVELS["full"].ladder, LEVELS["full"].points)
    keys = [c.key for g in groups.values() for c in g]
    assert len(keys) == len(set(keys)) == (12 + 4) * 4


def test_store_roundtrip_and_mismatched_identity_counts_as_missing(tmp_path):
    store = ResultStore(check_writable(tmp_path / "out"))
    case = profile_case("linear", "gp-u0m", "mvt", 0.1)
    assert store.load(case) is None
    store.save(case, {"value": [1.0, 2.0]}, 0.5)
    assert store.load(case)["result"] == {"value": [1.0, 2.0]}
    record = json.loads(store.path(case).read_text())
    record["case"]["params"]["h"] = 0.2  # a file that is not this case's
    store.path(case).write_text(json.dumps(record))
    assert store.load(case) is None
    store.path(case).write_text('{"case": ')  # truncated by hand: not trusted
    assert store.load(case) is None


def test_atomic_write_leaves_the_old_file_when_interrupted(tmp_path, monkeypatch):
    path = tmp_path / "a.json"
    atomic_write_text(path, "old")

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        atomic_write_text(path, "new")
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["a.json"]  # the temporary is removed


def test_check_writable_refuses_a_path_under_a_regular_file(tmp_path):
    (tmp_path / "f").write_text("x")
    with pytest.raises(InputError, match="output directory `--out` .* cannot be written"):
        check_writable(tmp_path / "f" / "out")
