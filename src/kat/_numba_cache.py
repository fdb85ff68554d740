"""Numba's on-disk cache keyed by the kat source.

Numba invalidates a cached function only when its own file changes, not when a function it inlines
(from another module) does; a stale kernel would silently run old rules. Keying the cache directory by
a hash of every module that uses numba makes any edit of compiled code recompile everything, while
unchanged code loads from the cache in well under a second.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
from pathlib import Path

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
