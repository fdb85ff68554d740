"""Packing many policies into flat arrays for one compiled batch."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Policy:
    """A policy as plain data: ``kind`` (see kat.policies.kinds) and its parameter arrays."""

    kind: int
    name: str
    floats: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ints: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    work: int = 0  # float64 work space the policy needs per decision


@dataclass(frozen=True)
class PolicyTable:
    """Policies concatenated: policy p has kind ``kinds[p]``, floats ``floats[f_off[p]:f_off[p+1]]`` and
    ints ``ints[i_off[p]:i_off[p+1]]``."""

    kinds: np.ndarray
    f_off: np.ndarray
    floats: np.ndarray
    i_off: np.ndarray
    ints: np.ndarray

    @classmethod
    def pack(cls, policies: list[Policy]) -> PolicyTable:
        if not policies:
            raise ValueError("a policy table needs at least one policy")
        kinds = np.array([p.kind for p in policies], dtype=np.int64)
        f_off = np.zeros(len(policies) + 1, dtype=np.int64)
        i_off = np.zeros(len(policies) + 1, dtype=np.int64)
        f_off[1:] = np.cumsum([len(p.floats) for p in policies])
        i_off[1:] = np.cumsum([len(p.ints) for p in policies])
        floats = np.concatenate([np.asarray(p.floats, dtype=np.float64) for p in policies])
        ints = np.concatenate([np.asarray(p.ints, dtype=np.int64) for p in policies])
        return cls(kinds, f_off, floats, i_off, ints, max(p.work for p in policies))

    work: int = 0

    def __len__(self) -> int:
        return len(self.kinds)
