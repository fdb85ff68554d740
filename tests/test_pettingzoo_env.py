"""The PettingZoo parallel environment: API conformance, and kat's episodes through the keepers."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import kat.envs
from kat.sim import evaluate


@pytest.mark.parametrize("task", ["3v2", "6v5"])
def test_passes_the_pettingzoo_parallel_api_test(task):
    parallel_api_test(kat.envs.parallel_env(task), num_cycles=400)


def test_holder_acts_and_kat_handcoded_episodes_are_reproduced():
    env = kat.envs.parallel_env("4v3")
    holds = []
    for e in range(4):
        obs, infos = env.reset(seed=2) if e == 0 else env.reset()
        while env.agents:
            acting = [a for a in env.agents if infos[a]["acting"]]
            assert acting == [env.holder]
            h = int(env.holder.split("_")[1])
            # the holder's observation is the simulator's own state vector
            np.testing.assert_array_equal(obs[env.holder], env.env.sim.full_state())
            action = env.kat_action("handcoded")
            others = {a: 0 for a in env.agents if a != env.holder}
            obs, rewards, terms, truncs, infos = env.step({env.holder: action, **others})
            assert len(set(rewards.values())) == 1 and h >= 0
        holds.append(infos["keeper_0"]["hold_cycles"])
    assert holds == list(evaluate("4v3", "handcoded", 4, 2).hold_cycles)


def test_the_holder_must_act():
    env = kat.envs.parallel_env("3v2")
    env.reset(seed=0)
    bystander = next(a for a in env.agents if a != env.holder)
    with pytest.raises(ValueError, match="has the ball and must act"):
        env.step({bystander: 1})
