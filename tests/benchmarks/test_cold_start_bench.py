"""Wall time of a fresh process answering a command: compile cache off, cold and warm (issue 15 item 1).

Skipped by default (addopts ``--benchmark-skip``); run with::

    python -m pytest tests/benchmarks/test_cold_start_bench.py --benchmark-only -p no:xdist \\
        --benchmark-json=cold_start.json

Each benchmark is one command, run as ``python -m sphverify.cli ...`` in a new interpreter; every
round runs, one right after the other (so that a change of the machine's load hits all alike),

- ``off``: ``SPHVERIFY_CACHE=0``, every process compiles (sphverify before the cache);
- ``cold``: an emptied cache directory (the first process after an install or a change of the
  sources: it compiles and writes);
- ``warm``: the directory the ``cold`` run just filled (every later process);
- ``floor`` (first): a new interpreter that imports numpy and numba and calls one trivial compiled
  function (numba then imports its numpy support, and through it scipy.linalg): what any
  process that runs numba code pays before sphverify runs a line.

pytest-benchmark times the whole round; ``extra_info`` holds each mode's times (``seconds``), the
fastest of each (``min_seconds``) and the ratios ``warm_over_off``, ``warm_over_floor`` and
``cold_over_off`` of those. On a shared machine read the ratios, not the absolute times.
``python tests/benchmarks/test_cold_start_bench.py cold_start.json`` prints them as a Markdown
table (the README's). The issue's targets (an idle machine): warm ``laplacian`` <= 1.5 s for
every kernel, warm tiny ``simulate`` <= 2 s. ``COLD_START_ROUNDS`` (default 3) sets the rounds.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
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
    env["SPHVERIFY_CACHE_DIR"] = str(cache)     # floor: numba's own caching is untouched anyway
    if mode == "off":
        env["SPHVERIFY_CACHE"] = "0"
    return env


def _run(argv, env):
    done = subprocess.run(argv, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, check=False)
    assert done.returncode == 0, done.stderr


MODES = ("floor", "off", "cold", "warm")
_FLOOR = "import numpy, numba; numba.njit(lambda x: x + 1.0)(1.0)"


@pytest.mark.parametrize("command", list(COMMANDS))
def test_fresh_process(benchmark, command, tmp_path):
    cache = tmp_path / "cache"
    cli = [sys.executable, "-m", "sphverify.cli", *COMMANDS[command]]
    runs = {"floor": ([sys.executable, "-c", _FLOOR], _env(cache, "floor")),
            "off": (cli, _env(cache, "off")), "cold": (cli, _env(cache, "cold")),
            "warm": (cli, _env(cache, "warm"))}
    seconds = {mode: [] for mode in MODES}

    def one_round():               # the modes alternate within every round
        for mode in MODES:
            if mode == "cold":
                shutil.rmtree(cache, ignore_errors=True)
            start = time.perf_counter()
            _run(*runs[mode])
            seconds[mode].append(time.perf_counter() - start)

    benchmark.group = "cold start"
    benchmark.pedantic(one_round, rounds=ROUNDS, iterations=1)
    best = {mode: min(t) for mode, t in seconds.items()}
    benchmark.extra_info.update(
        command="sphverify " + " ".join(COMMANDS[command]), floor_command=f"python -c {_FLOOR!r}",
        seconds=seconds, min_seconds=best,
        warm_over_off=best["warm"] / best["off"], warm_over_floor=best["warm"] / best["floor"],
        cold_over_off=best["cold"] / best["off"])
    assert any(cache.iterdir())


def markdown(path) -> str:
    """The table of a ``--benchmark-json`` file of this module: fastest round per mode, and ratios."""
    rows = ["| command | floor (s) | off (s) | cold (s) | warm (s) | warm / off | warm / floor | cold / off |",
            "|---|---|---|---|---|---|---|---|"]
    for bench in json.loads(Path(path).read_text())["benchmarks"]:
        x = bench["extra_info"]
        t = x["min_seconds"]
        rows.append(f"| `{x['command']}` | {t['floor']:.2f} | {t['off']:.2f} | {t['cold']:.2f} | "
                    f"{t['warm']:.2f} | {x['warm_over_off']:.3f} | {x['warm_over_floor']:.2f} | "
                    f"{x['cold_over_off']:.2f} |")
    return "\n".join(rows)


if __name__ == "__main__":
    print(markdown(sys.argv[1]))
