"""Wall time of a fresh process answering a command: compile cache off, cold and warm (issue 15 item 1).

Skipped by default (addopts ``--benchmark-skip``); run with::

    python -m pytest tests/benchmarks/test_cold_start_bench.py --benchmark-only -p no:xdist \\
        --benchmark-json=cold_start.json

Each group is one command, run as ``python -m sphverify.cli ...`` in a new interpreter, with

- ``off``: ``SPHVERIFY_CACHE=0``, every process compiles (sphverify before the cache);
- ``cold``: an empty cache directory before every round (the first process after an install or a
  change of the sources: it compiles and writes);
- ``warm``: the cache directory filled once before the rounds (every later process);
- ``floor``: ``python -c "import numpy, numba"``, what any process that uses numba pays before
  sphverify runs a line (in the ``imports`` group).

The groups run one after another; read the ratios inside a group (pytest-benchmark's table puts
them in parentheses), not the absolute times, when the machine is shared. The issue's targets
(an idle machine): warm ``laplacian`` <= 1.5 s for every kernel, warm tiny ``simulate`` <= 2 s.
``COLD_START_ROUNDS`` (default 3) sets the rounds per mode.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ROUNDS = int(os.environ.get("COLD_START_ROUNDS", "3"))
KERNELS = ("gaussian", "gaussian3", "wendland-c2", "wendland-c4", "cubic-spline", "quintic-spline")
COMMANDS = {
    **{f"laplacian-{k}": ["laplacian", "--kernel", k] for k in KERNELS},
    "simulate-tiny-rows": ["simulate", "couette", "--h", "0.1"],
    "simulate-tiny-particles": ["simulate", "couette", "--h", "0.1", "--solver", "particles"],
}


def _env(cache, mode):
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SPHVERIFY_CACHE", "NUMBA_"))}
    env["SPHVERIFY_CACHE_DIR"] = str(cache)
    if mode == "off":
        env["SPHVERIFY_CACHE"] = "0"
    return env


def _run(argv, env):
    done = subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, check=False)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("mode", ["off", "cold", "warm"])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_fresh_process(benchmark, command, mode, tmp_path):
    cache = tmp_path / "cache"
    argv = [sys.executable, "-m", "sphverify.cli", *COMMANDS[command]]
    env = _env(cache, mode)
    if mode == "warm":
        _run(argv, env)

    def setup():
        if mode == "cold":
            shutil.rmtree(cache, ignore_errors=True)

    benchmark.group = f"cold start: {command}"
    benchmark.extra_info.update(command=" ".join(COMMANDS[command]), mode=mode)
    benchmark.pedantic(_run, args=(argv, env), setup=setup, rounds=ROUNDS, iterations=1)
    if mode != "off":
        assert any(cache.iterdir())


def test_import_floor(benchmark):
    benchmark.group = "cold start: imports"
    benchmark.extra_info.update(command="python -c 'import numpy, numba'", mode="floor")
    argv = [sys.executable, "-c", "import numpy, numba"]
    benchmark.pedantic(_run, args=(argv, dict(os.environ)), rounds=ROUNDS, iterations=1)
