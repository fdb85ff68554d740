"""Numba's on-disk cache keyed by the kat source.

Numba invalidates a cached function only when its own file changes, not when a function it inlines
(from another module) does; a stale kernel would silently run old rules. Keying the cache directory by
a hash of the whole package source makes any edit recompile everything, while unchanged code loads
from the cache in well under a second.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def source_hash(root: Path = PACKAGE_DIR) -> str:
    """sha256 over the relative paths and contents of every .py file of the package."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def configure_numba_cache() -> None:
    """Point numba's cache at ``$KAT_CACHE_DIR`` (default ``~/.cache/kat``)/numba/<source hash>,
    unless the user set NUMBA_CACHE_DIR."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    base = Path(os.environ.get("KAT_CACHE_DIR") or Path.home() / ".cache" / "kat")
    cache_dir = str(base / "numba" / source_hash()[:16])
    os.environ["NUMBA_CACHE_DIR"] = cache_dir
    if "numba" in sys.modules:
        from numba.core import config

        config.CACHE_DIR = cache_dir
