"""The one place sphverify's compiled functions get their decorator: ``njit``.

Every compiled function in the package is declared with ``from .._jit import njit`` (never
``numba.njit`` directly), so that how they are compiled and cached is decided here once.

Compile cache
-------------
``njit`` is ``numba.njit`` plus numba's on-disk cache, kept in a directory of its own keyed by
sphverify's version and a hash of *all* of the package's sources (every ``.py`` file under the
package), of the numba and numpy versions and of numba's code-generation settings
(``NUMBA_OPT``, ``NUMBA_BOUNDSCHECK``, ``NUMBA_DEBUGINFO``)::

    $SPHVERIFY_CACHE_DIR/<version>-<hash>/            (if SPHVERIFY_CACHE_DIR is set)
    $XDG_CACHE_HOME/sphverify/<version>-<hash>/       (else; ~/.cache when XDG_CACHE_HOME is unset)

numba's own cache checks only the stamp of the file that defines a function, although the
machine code it stores has every compiled callee inlined, from whatever file: a changed shape
function in ``kernels/`` would leave the operators running the old one. Keying the directory by
the whole package means that any change of any source file starts from an empty directory.
``SPHVERIFY_CACHE=0`` (or ``off``/``no``/``false``) switches the cache off: every process
compiles, as plain ``numba.njit`` does. When the directory cannot be created or written the
cache is off too (silently, as numba does), never an error.

Only sphverify's own functions are affected: the cache is attached to the dispatchers this
``njit`` creates, numba's locators and ``NUMBA_CACHE_DIR`` (which apply to the user's
``cache=True`` functions) are untouched.

Differences from numba's stock cache (a subclass of its ``Cache``, see ``_PackageCache``):

- closure variables that are compiled functions (the kernel dispatch of ``kernels/_jit``) enter
  the index key by the function's module, qualified name and own closure (closures of one
  factory differ by their cells) instead of numba's pickle of the dispatcher, which holds a
  per-process random id and would never match in another process. The names are enough
  because the directory is keyed by the package's sources.
- a function taking a compiled function as an *argument* (``kernels/_jit.map_scalar(fn, q)``)
  is not cached: a loaded overload of it misses numba's in-memory dispatch, so every call would
  load it from disk again (milliseconds and a new library each call). It is compiled in every
  process, as numba does without a cache; the package's own maps (``kernels/_jit.MAPS``) take no
  function argument.
- a data file is named by a hash of its index key, not by a counter, and written before the
  index; so two processes that save different signatures of one function at the same time
  (xdist workers, ``reproduce --jobs``, dask) can lose an index entry (compiled again later)
  but never make an entry point at the other's code. numba writes every file atomically
  (a temporary file and ``os.replace``).

Keyed directories of other versions or sources are left in place (checkouts of different
sources can share the root), within limits: a process that creates a new keyed directory removes
the others unused (their modification time, refreshed once by every process that uses one) for
:data:`PRUNE_AFTER_DAYS` days, and those unused for a day beyond the :data:`KEEP` most recently
used. ``clear_cache()`` removes them all.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from functools import lru_cache
from pathlib import Path

import numba
import numpy as np
from numba.core import caching, dispatcher as _dispatcher, serialize, sigutils, types

__all__ = ["njit", "cache_dir", "cache_root", "clear_cache", "PRUNE_AFTER_DAYS", "KEEP"]

#: When a process creates a keyed directory, it removes the others unused for this many days,
#: and those unused for a day that are not among the KEEP most recently used (with the new one).
PRUNE_AFTER_DAYS = 30
KEEP = 8

_PACKAGE = Path(__file__).resolve().parent
_OFF = {"0", "off", "no", "false"}


def njit(*args, **options):
    """``numba.njit`` with sphverify's compile cache (module docstring).

    Takes what ``numba.njit`` takes (``@njit``, ``@njit(**options)``, ``@njit(signature, ...)``);
    ``cache=`` is decided here and must not be passed.

    Returns
    -------
    numba.core.dispatcher.Dispatcher or callable
        The dispatcher, or a decorator that makes one.
    """
    if "cache" in options:
        raise TypeError("sphverify._jit.njit decides the caching itself: do not pass `cache`")
    if len(args) == 1 and callable(args[0]) and not isinstance(args[0], (str, types.Type)):
        return _with_cache(numba.njit(**options)(args[0]))
    sigs = args[0] if args else None

    def decorate(func):
        dispatcher = _with_cache(numba.njit(**options)(func))
        if sigs is not None:      # eager compilation, as numba.njit(signature) does
            for sig in (sigs if isinstance(sigs, list) else [sigs]):
                dispatcher.compile(sig)
            dispatcher.disable_compile()
        return dispatcher

    if len(args) > 1:
        raise TypeError("njit takes at most one positional argument (a signature or a function)")
    return decorate


def cache_root() -> Path:
    """The directory that holds the keyed cache directories, whether or not it exists.

    Returns
    -------
    pathlib.Path
        ``$SPHVERIFY_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/sphverify`` (``~/.cache/sphverify``).
    """
    explicit = os.environ.get("SPHVERIFY_CACHE_DIR")
    if explicit:
        return Path(explicit).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "sphverify"


def cache_dir() -> Path | None:
    """This installation's keyed cache directory.

    Returns
    -------
    pathlib.Path or None
        ``cache_root() / "<version>-<hash>"``; None when ``SPHVERIFY_CACHE`` switches the cache off.
    """
    if os.environ.get("SPHVERIFY_CACHE", "1").strip().lower() in _OFF:
        return None
    return cache_root() / _key()


def clear_cache() -> list[Path]:
    """Remove every keyed directory under :func:`cache_root` (all versions and sources).

    Processes running meanwhile keep their loaded code and write again on their next compile.

    Returns
    -------
    list of pathlib.Path
        The removed directories (only those with sphverify's mark file: nothing else is touched).
    """
    root = cache_root()
    removed = [p for p in sorted(root.glob("*-*")) if p.is_dir() and (p / _MARK).exists()]
    for p in removed:
        shutil.rmtree(p, ignore_errors=True)
    return removed


# ------------------------------------------------------------------ the key
_CODEGEN_SETTINGS = ("OPT", "BOUNDSCHECK", "DEBUGINFO_DEFAULT", "FULL_TRACEBACKS")
_MARK = "sphverify-jit-cache"     # a file in every keyed directory: what clear/prune may delete


@lru_cache(maxsize=None)
def _key() -> str:
    """``<version>-<hash>``: sphverify's version, a hash of its sources, numba's and numpy's versions
    and numba's code-generation settings (``NUMBA_OPT``, ``NUMBA_BOUNDSCHECK``, ...)."""
    from . import __version__

    # numba's settings that change the machine code it makes (its cache ignores them)
    settings = {name: getattr(numba.config, name, None) for name in _CODEGEN_SETTINGS}
    digest = hashlib.sha256(f"numba {numba.__version__} numpy {np.__version__} {settings}\n".encode())
    for path in sorted(_PACKAGE.rglob("*.py")):
        digest.update(path.relative_to(_PACKAGE).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return f"{__version__}-{digest.hexdigest()[:16]}"


@lru_cache(maxsize=None)
def _ready_dir() -> Path | None:
    """The keyed directory, created, marked and proven writable once per process; None if unusable."""
    path = cache_dir()
    if path is None:
        return None
    try:
        created = not path.is_dir()
        path.mkdir(parents=True, exist_ok=True)
        mark = path / _MARK
        if not mark.exists():
            mark.write_text("sphverify compile cache (numba); safe to delete\n")
        os.utime(path)                 # "last used", for pruning
        probe = path / f".probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError:
        return None
    if created:
        _prune(path)
    return path


def _prune(keep: Path) -> None:
    """Remove the keyed siblings of `keep` that :data:`PRUNE_AFTER_DAYS` and :data:`KEEP` allow."""
    now = time.time()
    used = []
    for p in keep.parent.glob("*-*"):
        try:
            if p != keep and (p / _MARK).exists():
                used.append((p.stat().st_mtime, p))
        except OSError:
            pass
    used.sort(reverse=True)                       # most recently used first
    for rank, (mtime, p) in enumerate(used, start=1):
        idle_days = (now - mtime) / 86400.0
        if idle_days > PRUNE_AFTER_DAYS or (rank >= KEEP and idle_days > 1.0):
            shutil.rmtree(p, ignore_errors=True)


# ---------------------------------------------------------- numba's machinery
def _is_ours(func) -> bool:
    """True for a plain function defined in one of sphverify's source files."""
    code = getattr(func, "__code__", None)
    return code is not None and _in_package(code.co_filename)


@lru_cache(maxsize=None)
def _in_package(filename: str) -> bool:
    try:
        return Path(filename).resolve().is_relative_to(_PACKAGE)
    except (OSError, ValueError):
        return False


def _stable(value):
    """`value` with sphverify's compiled functions replaced by their names (for the index key).

    Raises ``_Uncachable`` for a compiled function from outside the package.
    """
    if isinstance(value, types.Dispatcher):
        # a compiled function as an *argument*: numba's loaded overload would carry another
        # dispatcher type than the caller's, miss in memory and be loaded again on every call
        raise _Uncachable(value)
    if isinstance(value, _dispatcher.Dispatcher):
        if not _is_ours(value.py_func):
            raise _Uncachable(value)
        # closures of one factory share module and qualname: their cells tell them apart
        cells = tuple(c.cell_contents for c in value.py_func.__closure__ or ())
        return ("dispatcher", value.py_func.__module__, value.py_func.__qualname__, _stable(cells))
    if isinstance(value, tuple):
        return tuple(_stable(v) for v in value)
    return value


class _Uncachable(Exception):
    """A signature or closure holds something that has no name valid across processes."""


class _Locator(caching._CacheLocator):
    """Every function of the package in the one keyed directory (flat: names carry the module)."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._path = str(_ready_dir())

    def ensure_cache_path(self):
        os.makedirs(self._path, exist_ok=True)

    def get_cache_path(self):
        return self._path

    def get_source_stamp(self):
        return _key()                  # the directory is keyed by the sources already

    def get_disambiguator(self):
        return str(self._lineno)


class _Impl(caching.CompileResultCacheImpl):
    def __init__(self, py_func):      # numba's picks a locator by trying its list; ours is fixed
        self._lineno = py_func.__code__.co_firstlineno
        self._locator = _Locator(py_func, py_func.__code__.co_filename)
        # the module's dotted path, not only the file's base name: the directory is flat
        fullname = f"{py_func.__module__}.{py_func.__qualname__}"
        self._filename_base = self.get_filename_base(fullname, getattr(sys, "abiflags", ""))


class _IndexFile(caching.IndexDataCacheFile):
    def save(self, key, data):
        name = self._data_name_pattern.format(
            number=int(hashlib.sha256(serialize.dumps(key)).hexdigest()[:12], 16))
        self._save_data(name, data)    # data first: an index entry never names a missing file
        overloads = self._load_index()
        if overloads.get(key) != name:
            overloads[key] = name
            self._save_index(overloads)


class _PackageCache(caching.FunctionCache):
    """numba's function cache with a fixed locator, stable keys and key-named data files."""

    _impl_class = _Impl

    def __init__(self, py_func):
        super().__init__(py_func)
        self._cache_file = _IndexFile(cache_path=self._cache_path,
                                      filename_base=self._impl.filename_base,
                                      source_stamp=self._impl.locator.get_source_stamp())

    def load_overload(self, sig, target_context):
        try:
            self._stable_parts(sig)
        except _Uncachable:
            return None
        return super().load_overload(sig, target_context)

    def save_overload(self, sig, data):
        try:
            self._stable_parts(sig)
        except _Uncachable:
            return
        super().save_overload(sig, data)

    def _stable_parts(self, sig):
        """The argument types, return type and closure variables, compiled functions by name."""
        args, ret = sigutils.normalize_signature(sig)
        cells = self._py_func.__closure__ or ()
        return _stable(tuple(args)), ret, _stable(tuple(c.cell_contents for c in cells))

    def _index_key(self, sig, codegen):
        args, ret, cvars = self._stable_parts(sig)
        return (args, ret, codegen.magic_tuple(),
                hashlib.sha256(self._py_func.__code__.co_code).hexdigest(),
                hashlib.sha256(serialize.dumps(cvars)).hexdigest())


def _with_cache(dispatcher):
    """Attach the package cache to `dispatcher` (a no-op when the cache is off or unusable)."""
    if isinstance(dispatcher, _dispatcher.Dispatcher) and _ready_dir() is not None \
            and _is_ours(dispatcher.py_func):
        dispatcher._cache = _PackageCache(dispatcher.py_func)
    return dispatcher
