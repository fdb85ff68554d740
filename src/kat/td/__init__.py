"""Temporal-difference baselines (chapter 5): SMDP SARSA(λ) and Q(λ) over one-dimensional tile
coding, weight transfer between tasks (Algorithm 5) and the transfer metrics of §5.5.3.

Entry points: :class:`TDConfig` (parameters), :class:`Learner` (compiled learning in blocks of
episodes), :func:`run_td` (one run's artifacts), :func:`load_run`, :func:`transfer_weights`,
:func:`transfer_metrics`. Choices and sources: docs/fidelity.md, "TD learning".
"""

from typing import TYPE_CHECKING

from kat._lazy import lazy_exports

if TYPE_CHECKING:  # the exports, as imports (kat.code_hash reads these; they load on first use)
    from kat.td.config import TDConfig, default_episodes
    from kat.td.learn import Learner
    from kat.td.metrics import transfer_metrics
    from kat.td.run import TDRunSpec, Transfer, load_run, run_td
    from kat.td.tiles import TileCoding
    from kat.td.transfer import transfer_weights

__all__ = [
    "Learner",
    "TDConfig",
    "TDRunSpec",
    "TileCoding",
    "Transfer",
    "default_episodes",
    "load_run",
    "run_td",
    "transfer_metrics",
    "transfer_weights",
]

__getattr__ = lazy_exports(__name__, __file__)
