"""Temporal-difference baselines (chapter 5): SMDP SARSA(λ) and Q(λ) over one-dimensional tile
coding, weight transfer between tasks (Algorithm 5) and the transfer metrics of §5.5.3.

Entry points: :class:`TDConfig` (parameters), :class:`Learner` (compiled learning in blocks of
episodes), :func:`run_td` (one run's artifacts), :func:`load_run`, :func:`transfer_weights`,
:func:`transfer_metrics`. Choices and sources: docs/fidelity.md, "TD learning".
"""

from importlib import import_module

# Exported lazily (PEP 562): importing kat.td.config (as every study does, e.g. an NE job) must not import
# the learner, the runs and pandas.
_EXPORTS = {
    "TDConfig": "kat.td.config",
    "default_episodes": "kat.td.config",
    "Learner": "kat.td.learn",
    "transfer_metrics": "kat.td.metrics",
    "TDRunSpec": "kat.td.run",
    "Transfer": "kat.td.run",
    "load_run": "kat.td.run",
    "run_td": "kat.td.run",
    "TileCoding": "kat.td.tiles",
    "transfer_weights": "kat.td.transfer",
}


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'kat.td' has no attribute {name!r}")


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
