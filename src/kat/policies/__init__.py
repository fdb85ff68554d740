"""Keeper policies that run inside the compiled episode loop.

A policy is plain data: a kind (an integer the kernel dispatches on) plus float and integer parameter
arrays. The fixed baselines live in :mod:`kat.policies.baselines`; evolved networks (NEAT, HyperNEAT)
add kinds of their own.
"""

from kat.policies.baselines import BASELINES, HandCoded, Hold, Random, make_baseline
from kat.policies.table import Policy, PolicyTable

__all__ = ["BASELINES", "HandCoded", "Hold", "Policy", "PolicyTable", "Random", "make_baseline"]
