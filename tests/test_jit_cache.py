"""The compile cache of ``sphverify._jit.njit``: never stale, hit by a second process, scoped to sphverify.

Every check runs in fresh subprocesses with ``SPHVERIFY_CACHE_DIR`` in a temporary directory, so
that "compiled" and "loaded" are decided by that process alone. A process reports, for every
dispatcher of the package, whether it compiled (``stats.cache_misses``) or loaded
(``stats.cache_hits``) anything.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numba
import numpy as np
import pytest

import sphverify
from sphverify import _jit
from sphverify.kernels._jit import map_scalar

PACKAGE = Path(sphverify.__file__).resolve().parent

#: Runs the code in argv[1] (which sets ``result``), then prints one JSON line: the result, which
#: package was imported, the keyed cache directory and the package's compiled / loaded functions.
_PROBE = textwrap.dedent("""
    import contextlib, gc, io, json, sys
    from numba.core.dispatcher import Dispatcher
    import sphverify, sphverify._jit
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(sys.argv[1])
    ours = [d for d in gc.get_objects()
            if isinstance(d, Dispatcher) and d.py_func.__module__.startswith("sphverify.")]
    name = lambda d: d.py_func.__module__ + "." + d.py_func.__qualname__
    print(json.dumps({"result": result, "stdout": out.getvalue(), "package": sphverify.__file__,
                      "cache_dir": str(sphverify._jit.cache_dir()),
                      "compiled": sorted(name(d) for d in ours if d.stats.cache_misses),
                      "loaded": sorted(name(d) for d in ours if d.stats.cache_hits)}))
""")

#: The continuous Laplacian near a wall for the Wendland C2 kernel: compiled code in operators/
#: (polar quadrature) calling kernels/_jit's dispatch calling kernels/wendland's w'(q)/q.
_LAPLACIAN = ("from sphverify import laplacian\n"
              "result = laplacian('quadratic', 'gp-u0m', 'mvt', 'wendland-c2', 0.1, [0.0, 0.05, 0.25],"
              " method='polar', order=16).tolist()")


def _env(cache, **extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SPHVERIFY_CACHE", "NUMBA_"))}
    env.update(SPHVERIFY_CACHE_DIR=str(cache), **extra)
    return env


def _probe(code, cache, *, pythonpath=None, **extra):
    """Run `code` in a fresh interpreter (cache root `cache`); its report (see _PROBE)."""
    env = _env(cache, **extra)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    done = subprocess.run([sys.executable, "-c", _PROBE, code], capture_output=True, text=True,
                          env=env, cwd=pythonpath or PACKAGE.parent, check=False, timeout=900)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.splitlines()[-1])


def _cli(*argv):
    return f"from sphverify.cli import main\nresult = main({list(argv)!r})"


@pytest.fixture
def package_copy(tmp_path):
    """A copy of the package's sources (no bytecode, no cache) importable from ``tmp_path/src``."""
    src = tmp_path / "src"
    shutil.copytree(PACKAGE, src / "sphverify", ignore=shutil.ignore_patterns("__pycache__"))
    return src


def test_a_changed_callee_in_another_file_is_never_run_stale(package_copy, tmp_path):
    cache = tmp_path / "cache"
    first = _probe(_LAPLACIAN, cache, pythonpath=package_copy)
    assert Path(first["package"]).resolve().is_relative_to(package_copy)
    assert "sphverify.operators._polar_jit.polar_profile" in first["compiled"]
    again = _probe(_LAPLACIAN, cache, pythonpath=package_copy)
    assert again["compiled"] == [] and again["loaded"], "a second process compiled"
    assert again["result"] == first["result"]

    # w'(q)/q of the Wendland C2 doubled, in kernels/wendland.py: the operator's compiled code,
    # in operators/, calls it through kernels/_jit; a stale cache would give the old values
    wendland = package_copy / "sphverify" / "kernels" / "wendland.py"
    text = wendland.read_text()
    assert text.count("    return -5.0 * a**3\n") == 1
    wendland.write_text(text.replace("    return -5.0 * a**3\n", "    return -10.0 * a**3\n"))
    edited = _probe(_LAPLACIAN, cache, pythonpath=package_copy)
    assert edited["cache_dir"] != first["cache_dir"]
    assert Path(edited["cache_dir"]).parent == Path(first["cache_dir"]).parent == cache
    assert "sphverify.kernels.wendland.wendland_c2_dw_over_q" in edited["compiled"]
    # the Laplacian is linear in w'(q)/q: doubling it doubles L (the kernel's sigma is unchanged)
    np.testing.assert_allclose(edited["result"], 2.0 * np.asarray(first["result"]), rtol=1e-12)


_OTHER_KERNELS = ("gaussian", "gaussian3", "wendland-c4", "cubic-spline", "quintic-spline")


@pytest.mark.parametrize("kernel", ["wendland-c2", *(pytest.param(k, marks=pytest.mark.slow)
                                                     for k in _OTHER_KERNELS)])
def test_a_second_process_compiles_nothing_for_laplacian_and_concurrent_writers_agree(kernel, tmp_path):
    cache = tmp_path / "cache"
    code = _cli("laplacian", "--kernel", kernel, "--json")
    env = _env(cache)
    # two cold processes writing the same cache directory at the same time (xdist, --jobs, dask)
    cold = [subprocess.Popen([sys.executable, "-c", _PROBE, code], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env, cwd=PACKAGE.parent)
            for _ in range(2)]
    reports = []
    for proc in cold:
        out, err = proc.communicate(timeout=900)
        assert proc.returncode == 0, err
        reports.append(json.loads(out.splitlines()[-1]))
    assert any(r["compiled"] for r in reports)
    warm = _probe(code, cache)
    assert warm["compiled"] == [] and warm["loaded"]
    assert warm["result"] == 0
    assert warm["stdout"] == reports[0]["stdout"] == reports[1]["stdout"]


def test_a_second_process_compiles_nothing_for_a_tiny_simulate(tmp_path):
    cache = tmp_path / "cache"
    code = _cli("simulate", "couette", "--h", "0.1", "--json")
    cold = _probe(code, cache)
    assert "sphverify.solver._rows_jit.run_rows" in cold["compiled"]
    warm = _probe(code, cache)
    assert warm["compiled"] == [], "a second process compiled"
    assert "sphverify.solver._rows_jit.run_rows" in warm["loaded"]
    drop = lambda r: {k: v for k, v in json.loads(r["stdout"]).items() if "wall_time" not in k}
    assert drop(warm) == drop(cold)


def test_switched_off_or_unwritable_the_cache_writes_nothing_and_the_answer_is_the_same(tmp_path):
    code = ("from sphverify.kernels import KERNELS\n"
            "result = KERNELS.resolve('quintic-spline').dwds_over_s([0.0, 0.3, 1.7], 0.5).tolist()")
    on = _probe(code, tmp_path / "cache")
    off = _probe(code, tmp_path / "off", SPHVERIFY_CACHE="off")
    assert off["cache_dir"] == "None" and off["loaded"] == [] and off["compiled"]
    assert not (tmp_path / "off").exists()
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    unwritable = _probe(code, blocker / "cache")      # its parent is a regular file
    assert unwritable["loaded"] == [] and unwritable["compiled"]
    assert on["result"] == off["result"] == unwritable["result"]


def test_users_numba_functions_keep_numbas_own_caching():
    def double(x):
        return 2.0 * x

    user = numba.njit(double)
    assert type(user._cache).__name__ == "NullCache"        # not switched on behind the user's back
    if type(map_scalar._cache) is not _jit._PackageCache:
        pytest.skip("the package cache is off or not writable in this process")
    # a sphverify function called with a user's compiled function works, and is not cached
    # (the user's function has no name valid in another process)
    np.testing.assert_array_equal(map_scalar(user, np.array([1.0, 2.5])), [2.0, 5.0])
    sig = next(s for s in map_scalar.stats.cache_misses if s[0] == numba.typeof(user))
    with pytest.raises(_jit._Uncachable):
        map_scalar._cache._stable_parts(sig)


def test_the_key_is_the_version_and_a_hash_of_every_source_file(package_copy, tmp_path, monkeypatch):
    key = _jit._key()
    assert key.startswith(f"{sphverify.__version__}-")
    # any .py file counts, also one without compiled code
    code = ("import sphverify._jit as j\nresult = j._key()")
    before = _probe(code, tmp_path / "c", pythonpath=package_copy)["result"]
    (package_copy / "sphverify" / "reports" / "tables.py").open("a").write("\n# edited\n")
    after = _probe(code, tmp_path / "c", pythonpath=package_copy)["result"]
    assert before == key != after
    monkeypatch.setenv("SPHVERIFY_CACHE_DIR", str(tmp_path / "root"))
    assert _jit.cache_dir() == tmp_path / "root" / key
    monkeypatch.setenv("SPHVERIFY_CACHE", "0")
    assert _jit.cache_dir() is None


def test_clear_cache_removes_only_marked_keyed_directories(tmp_path, monkeypatch):
    monkeypatch.setenv("SPHVERIFY_CACHE_DIR", str(tmp_path))
    (tmp_path / "0.0.1-aaaa").mkdir()
    (tmp_path / "0.0.1-aaaa" / _jit._MARK).write_text("")
    (tmp_path / "not-ours").mkdir()
    assert _jit.clear_cache() == [tmp_path / "0.0.1-aaaa"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["not-ours"]


def test_creating_a_keyed_directory_prunes_long_unused_ones(tmp_path):
    day = 86400.0
    now = time.time()

    def keyed(name, idle_days):
        path = tmp_path / name
        path.mkdir()
        (path / _jit._MARK).write_text("")
        os.utime(path, (now - idle_days * day, now - idle_days * day))
        return path

    stale = keyed("0.0.1-stale", _jit.PRUNE_AFTER_DAYS + 1)
    recent = [keyed(f"0.0.1-recent{i}", 0.01 * i) for i in range(_jit.KEEP + 2)]   # used today
    idle = [keyed(f"0.0.1-idle{i}", 2.0 + i) for i in range(2)]                       # two days +
    unmarked = tmp_path / "0.0.1-unmarked"
    unmarked.mkdir()
    os.utime(unmarked, (now - 99 * day, now - 99 * day))
    new = keyed("0.0.1-new", 0.0)
    _jit._prune(new)
    left = {p.name for p in tmp_path.iterdir()}
    assert stale.name not in left and not any(p.name in left for p in idle)
    assert {p.name for p in recent} | {new.name, unmarked.name} == left


def test_closures_of_one_factory_are_keyed_apart():
    """``kernels._jit`` builds w, w' and w'/q dispatchers from one factory (same module and
    qualname); as closure cells (``kernels._jit.MAPS``) they must not share a cache entry,
    or a second process would run w where w' was asked for."""
    from sphverify import _jit
    from sphverify.kernels import _jit as kj

    keys = {_jit._stable(f) for f in (kj.shape, kj.shape_derivative, kj.shape_derivative_over_q)}
    assert len(keys) == 3
