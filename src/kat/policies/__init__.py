"""Keeper policies that run inside the compiled episode loop.

A policy is plain data: a kind (an integer the kernel dispatches on) plus float and integer parameter
arrays. The fixed baselines live in :mod:`kat.policies.baselines`. A new controller (a compiled NEAT
network, a HyperNEAT substrate) plugs in by

1. adding its kind to :mod:`kat.policies.kinds`,
2. a compiled ``act(floats, ints, observation) -> action`` function over its arrays,
3. a branch in :func:`kat.policies.decide.decide` (and in ``needs_view13`` / ``needs_bev`` if it reads
   those observations), and
4. a :class:`Policy` (kind, floats, ints) built from the genome; many of them go through one compiled
   batch as a :class:`PolicyTable`, e.g. a whole generation of genomes times trials.
"""

from typing import TYPE_CHECKING

from kat._lazy import lazy_exports

if TYPE_CHECKING:  # the exports, as imports (kat.code_hash reads these; they load on first use)
    from kat.policies.baselines import BASELINES, HandCoded, Hold, Random, make_baseline
    from kat.policies.table import Policy, PolicyTable

__all__ = ["BASELINES", "HandCoded", "Hold", "Policy", "PolicyTable", "Random", "make_baseline"]

__getattr__ = lazy_exports(__name__, __file__)
