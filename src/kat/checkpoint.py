"""Checkpoints inside a run: the full state of an unfinished run, written atomically every few
generations (NE) or episode blocks (TD), so a rerun after a kill continues where it stopped and ends
with the same artifacts as an uninterrupted run (docs/reliability.md).

A checkpoint is one pickle holding a fingerprint of what it belongs to (the run's spec, its initial
state and the kat source) and the run's state; a checkpoint with another fingerprint is ignored, so a
changed config or code never resumes someone else's run.
"""

from __future__ import annotations

import hashlib
import json
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from kat.io import atomic_path

FORMAT = 1
# How often a run checkpoints unless told otherwise: NE runs every 5 generations, TD runs every 10
# episode blocks (the workflow's ``checkpoints`` section, ``kat evolve`` and ``kat td run``).
INTERVALS = {"ne_every": 5, "td_every": 10}


def fingerprint(*parts: Any) -> str:
    """sha256 of the parts (JSON-serialisable values or bytes), in order."""
    digest = hashlib.sha256()
    for part in parts:
        data = part if isinstance(part, bytes) else json.dumps(part, sort_keys=True, default=str).encode()
        digest.update(len(data).to_bytes(8, "little"))
        digest.update(data)
    return digest.hexdigest()


@dataclass(frozen=True)
class Checkpoint:
    """Where a run keeps its checkpoint and how often: every ``every`` steps (0 = never)."""

    path: Path
    every: int

    def __post_init__(self) -> None:
        if self.every < 0:
            raise ValueError(f"checkpoint interval must be >= 0, got {self.every}")

    def due(self, done: int, total: int) -> bool:
        """Whether to save after ``done`` of ``total`` steps (never after the last: the run ends)."""
        return self.every > 0 and done < total and done % self.every == 0

    def save(self, key: str, state: dict) -> None:
        with atomic_path(self.path) as tmp:
            tmp.write_bytes(pickle.dumps({"format": FORMAT, "key": key, "state": state}, protocol=4))

    def load(self, key: str) -> dict | None:
        """The saved state if a checkpoint for ``key`` exists, else None (removing a stale file)."""
        if not self.path.is_file():
            return None
        try:
            saved = pickle.loads(self.path.read_bytes())
        except Exception:  # a checkpoint is a cache: an unreadable one only costs the work it held
            saved = None
        if not isinstance(saved, dict) or saved.get("format") != FORMAT or saved.get("key") != key:
            self.clear()
            return None
        return saved["state"]

    def clear(self) -> None:
        """Remove the checkpoint, and any half-written copy a run killed during ``save`` left behind
        (atomic_path's temporary files: a run directory holds one run, so no other writer owns them)."""
        self.path.unlink(missing_ok=True)
        for stale in self.path.parent.glob(f".{self.path.name}.*.tmp"):
            stale.unlink(missing_ok=True)
