"""How many threads the solver's parallel loops run on, and numba's threading layer for them.

The parallel loops (``_viscous_jit.laplacian_halved``, ``_scattered_jit``) write disjoint
entries and reduce in a fixed order, so their results are the same bits for every thread
count and every layer; what the layer decides is only what is safe around them.

Threading layer: ``omp`` where numba can load it, else ``workqueue`` (both static: each
thread gets one fixed block of the iterations), set once here before any parallel function
runs; an explicit ``NUMBA_THREADING_LAYER`` in the environment wins. Why ``omp``: it is
thread-safe, so that several Python threads (a dask threaded scheduler, a user's thread pool)
may run sphverify at once, where ``workqueue`` aborts the process on a concurrent launch.
Its one hazard, GNU libgomp's fork-unsafety, does not arise in sphverify's own process
pools: they use the ``spawn`` context (``reports.runner``). ``tbb`` is not required.
``OMP_WAIT_POLICY`` defaults to ``PASSIVE`` (idle threads sleep instead of spinning).

The thread count is numba's (``NUMBA_NUM_THREADS``, default all cores) unless a call passes
``threads=`` (:func:`check_threads`, :func:`using_threads`); pools of worker processes give
each worker :func:`worker_threads` threads, so that they never oversubscribe the cores.
"""
from __future__ import annotations

import contextlib
import os

import numba
import numpy as np

from ..errors import InputError

__all__ = ["THREADING_LAYER", "check_threads", "using_threads", "worker_threads", "set_worker_threads"]


def _layer() -> str:
    # libgomp's threads spin after a parallel region by default, taking the core the serial part
    # between two regions needs: 3.5x slower on 2 busy cores, measured; passive waiting costs nothing
    # there. Read once when libgomp loads (below), and only if the environment does not say.
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    if os.environ.get("NUMBA_THREADING_LAYER"):
        return numba.config.THREADING_LAYER
    try:
        from numba.np.ufunc import omppool  # noqa: F401  (loads libgomp: is the omp layer usable?)
    except (ImportError, OSError):
        return "workqueue"
    return "omp"


#: The threading layer of the parallel loops (``numba.config.THREADING_LAYER``).
THREADING_LAYER = _layer()
numba.config.THREADING_LAYER = THREADING_LAYER


def check_threads(threads) -> int | None:
    """`threads` as an int in [1, ``numba.config.NUMBA_NUM_THREADS``], or None (numba's current count).

    Parameters
    ----------
    threads : int or None
        Threads of the parallel loops.

    Raises
    ------
    InputError
        Not None and not an integer in that range (a bool is not an integer here).
    """
    if threads is None:
        return None
    most = numba.config.NUMBA_NUM_THREADS
    if isinstance(threads, (bool, np.bool_)) or not isinstance(threads, (int, np.integer)) \
            or not 1 <= threads <= most:
        raise InputError(f"`threads` must be None or an integer in [1, {most}] (NUMBA_NUM_THREADS), "
                         f"got {threads!r}")
    return int(threads)


@contextlib.contextmanager
def using_threads(threads):
    """Run the block with numba's thread count set to `threads` (None: unchanged), restored after.

    Parameters
    ----------
    threads : int or None
        A value :func:`check_threads` returned.
    """
    if threads is None:
        yield
        return
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        yield
    finally:
        numba.set_num_threads(before)


def worker_threads(jobs, cores=None) -> int:
    """Threads for each of `jobs` worker processes sharing `cores` (default numba's count): cores // jobs, >= 1.

    Parameters
    ----------
    jobs : int
        Worker processes, >= 1.
    cores : int, optional
        Cores to share (default ``numba.config.NUMBA_NUM_THREADS``).
    """
    cores = numba.config.NUMBA_NUM_THREADS if cores is None else cores
    return max(1, cores // jobs)


def set_worker_threads(threads) -> None:
    """Initializer of a worker process: its parallel loops use `threads` threads (numba's main-thread count)."""
    numba.set_num_threads(threads)
