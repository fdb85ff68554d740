"""Artifact writing that never leaves a partial file behind: write to a temporary file in the target
directory, then rename it over the target (atomic on POSIX file systems)."""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq


@contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path next to ``path``; on success it replaces ``path``, on error it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    # mkstemp creates the file owner-only; give the artifact the permissions of an ordinary new file
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_parquet(frame, path: str | os.PathLike, metadata: dict | None = None) -> Path:
    """Write a pandas DataFrame as Parquet atomically; ``metadata`` (JSON-serialisable) goes into the
    schema metadata under the key ``kat``."""
    table = pa.Table.from_pandas(frame, preserve_index=False)
    if metadata:
        merged = dict(table.schema.metadata or {})
        merged[b"kat"] = json.dumps(metadata, sort_keys=True, default=str).encode()
        table = table.replace_schema_metadata(merged)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)
    return Path(path)


def read_parquet_metadata(path: str | os.PathLike) -> dict:
    """The ``kat`` schema metadata of a Parquet file written by :func:`write_parquet` ({} if none)."""
    raw = (pq.read_schema(path).metadata or {}).get(b"kat")
    return json.loads(raw) if raw else {}
