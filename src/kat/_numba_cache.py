"""Numba's on-disk cache keyed by the kat source.

Numba invalidates a cached function only when its own file changes, not when a function it inlines
(from another module) does; a stale kernel would silently run old rules. Keying the cache directory by
a hash of every module that uses numba makes any edit of compiled code recompile everything, while
unchanged code loads from the cache in well under a second.

Numba writes each cache file atomically (temp file + rename) but allocates data-file names from the
index without a lock: two processes compiling different signatures of one function at once (two
Snakemake jobs, two test workers, on a cold cache) can both take ``f.1.nbc``, and the index that
survives may name the other signature's machine code. :func:`serialise_index_writes` puts numba's
index-and-data update under an exclusive lock of the cache folder.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.abc
import importlib.util
import os
import re
import sys
from pathlib import Path

try:
    import fcntl
except ImportError:  # not POSIX: numba's own (unlocked) writes
    fcntl = None

PACKAGE_DIR = Path(__file__).resolve().parent
_USES_NUMBA = re.compile(rb"^\s*(import numba|from numba)", re.MULTILINE)


def source_hash(root: Path = PACKAGE_DIR, compiled_only: bool = False) -> str:
    """sha256 over the relative paths and contents of the package's .py files (only those that import
    numba when ``compiled_only``)."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        data = path.read_bytes()
        if compiled_only and not _USES_NUMBA.search(data):
            continue
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(data)
        digest.update(b"\0")
    return digest.hexdigest()


def configure_numba_cache() -> None:
    """Point numba's cache at ``$KAT_CACHE_DIR`` (default ``~/.cache/kat``)/numba/<source hash>,
    unless the user set NUMBA_CACHE_DIR."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    base = Path(os.environ.get("KAT_CACHE_DIR") or Path.home() / ".cache" / "kat")
    cache_dir = str(base / "numba" / source_hash(compiled_only=True)[:16])
    os.environ["NUMBA_CACHE_DIR"] = cache_dir
    if "numba" in sys.modules:
        from numba.core import config

        config.CACHE_DIR = cache_dir


LOCK_NAME = ".kat-index.lock"


def serialise_index_writes(cache_file_class: type) -> None:
    """Make ``cache_file_class.save`` (numba's ``IndexDataCacheFile``: read the index, pick a data-file
    name, write the index, write the data) hold an exclusive ``flock`` on ``<cache folder>/LOCK_NAME``
    throughout, so concurrent writers of one folder take turns and each sees the other's entries.
    Readers need no lock: every file is replaced atomically, and a name the index lists before its
    data file exists reads as a miss (a compile)."""
    save = cache_file_class.save
    if fcntl is None or getattr(save, "kat_locked", False):
        return

    @functools.wraps(save)
    def locked_save(self, key, data):
        with open(os.path.join(self._cache_path, LOCK_NAME), "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
            return save(self, key, data)

    locked_save.kat_locked = True
    cache_file_class.save = locked_save


class _LockOnImport(importlib.abc.MetaPathFinder):
    """Applies :func:`serialise_index_writes` as soon as ``numba.core.caching`` is imported, so that
    importing kat does not import numba (the job server's client must stay lean)."""

    def find_spec(self, name, path, target=None):
        if name != "numba.core.caching":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is None or spec.loader is None:
            return spec
        exec_module = spec.loader.exec_module

        def exec_and_lock(module):
            exec_module(module)
            serialise_index_writes(module.IndexDataCacheFile)

        spec.loader.exec_module = exec_and_lock
        return spec


def install_index_lock() -> None:
    """Lock numba's cache-index writes in this process (now if numba is loaded, else when it is)."""
    if "numba.core.caching" in sys.modules:
        serialise_index_writes(sys.modules["numba.core.caching"].IndexDataCacheFile)
    elif not any(isinstance(f, _LockOnImport) for f in sys.meta_path):
        sys.meta_path.insert(0, _LockOnImport())
