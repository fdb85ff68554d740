"""SARSA(λ) and Q(λ) updates on tiny hand-worked episodes; replacing traces, their decay and Watkins's cut;
action selection; the compiled loop against the simulator."""

from __future__ import annotations

import numpy as np
import pytest

from kat.sim import evaluate
from kat.td import Learner, TDConfig

# One tiling per variable: 13 active tiles in 3v2, so alpha = 1.3 is a step of 0.1 per tile.
HAND = TDConfig(alpha=1.3, gamma=0.5, lam=0.0, epsilon=0.0, n_tilings=1)
NF = 121  # features per action with one tiling: 5 * 5 + 6 * 10 + 2 * 18


def state(dist: float, angle: float) -> np.ndarray:
    s = np.full(13, dist)
    s[11:] = angle
    return s


S1 = state(0.0, 0.0)  # every variable in its tile 0
S2 = state(5.0, 5.0)  # distances in tile 1, angles still in tile 0 (shared with S1)
S3 = state(7.0, 50.0)  # tiles 2 and 5: disjoint from S1, S2, S4
S4 = state(10.0, 100.0)  # tiles 3 and 10


def tiles(learner: Learner, s: np.ndarray) -> np.ndarray:
    return learner.coding.active_tiles(s)


def expected(learner: Learner, *blocks) -> np.ndarray:
    """Weights with ``value`` added on the tiles of (action, state) for each (action, state, value)."""
    w = np.zeros_like(learner.weights)
    for a, s, value in blocks:
        w[a, tiles(learner, s)] += value
    return w


def test_coding_of_the_hand_states():
    learner = Learner("3v2", HAND)
    assert learner.coding.n_features == NF and learner.coding.n_active == 13
    shared = set(tiles(learner, S1)) & set(tiles(learner, S2))
    assert len(shared) == 2  # the two angle variables
    assert not set(tiles(learner, S3)) & (set(tiles(learner, S1)) | set(tiles(learner, S4)))


@pytest.mark.parametrize("algorithm", ["sarsa", "q"])
def test_first_episode_by_hand(algorithm):
    learner = Learner("3v2", HAND.replace(algorithm=algorithm))
    # keeper 0 holds at cycle 0 in S1, passes (action 1) at cycle 1 in S2; the episode ends at cycle 5
    actions = learner.replay([0, 0], [0, 1], [S1, S2], t_end=5, forced=[0, 1])
    assert actions.tolist() == [0, 1]
    # cycle 1: delta = r + gamma * Q(S2, 1) - Q(S1, 0) = 1 + 0 - 0; each S1 tile of action 0 gets 0.1 * 1
    # end: delta = r - Q(S2, 1) = 4 - 0 (no bootstrap); each S2 tile of action 1 gets 0.1 * 4
    np.testing.assert_allclose(learner.weights, expected(learner, (0, S1, 0.1), (1, S2, 0.4)), atol=1e-15)


@pytest.mark.parametrize("algorithm,delta", [("sarsa", 3 + 0.5 * 0.8 - 0.2), ("q", 3 + 0.5 * 1.3 - 0.2)])
def test_second_episode_bootstraps_sarsa_on_the_action_taken_q_on_the_best(algorithm, delta):
    learner = Learner("3v2", HAND.replace(algorithm=algorithm))
    learner.replay([0, 0], [0, 1], [S1, S2], t_end=5, forced=[0, 1])
    # Q(S2, 0) = 2 shared angle tiles * 0.1 = 0.2; in S1: Q(., 0) = 13 * 0.1 = 1.3, Q(., 1) = 2 * 0.4 = 0.8
    np.testing.assert_allclose(learner.coding.q_values(learner.weights, S1), [1.3, 0.8, 0.0])
    assert learner.coding.q_values(learner.weights, S2)[0] == pytest.approx(0.2)
    learner.replay([0, 0], [0, 3], [S2, S1], forced=[0, 1])  # no end: just the step at cycle 3
    # SARSA bootstraps on the action taken, Q(S1, 1) = 0.8; Q(λ) on the best one, Q(S1, 0) = 1.3
    want = expected(learner, (0, S1, 0.1), (1, S2, 0.4), (0, S2, 0.1 * delta))
    np.testing.assert_allclose(learner.weights, want, atol=1e-14)


def test_eq_5_1_read_literally_negates_the_terminal_reward():
    learner = Learner("3v2", HAND.replace(terminal_reward="negated"))
    learner.replay([0, 0], [0, 1], [S1, S2], t_end=5, forced=[0, 1])
    np.testing.assert_allclose(learner.weights, expected(learner, (0, S1, 0.1), (1, S2, -0.4)), atol=1e-15)


def test_each_keeper_has_its_own_smdp_step_and_all_get_a_terminal_update():
    learner = Learner("3v2", HAND)
    # keeper 0 passes at 0; keeper 1 decides at 4 and 5; keeper 0 again at 9; the episode ends at 12
    learner.replay([0, 1, 1, 0], [0, 4, 5, 9], [S1, S3, S4, S3], t_end=12, forced=[1, 0, 0, 2])
    want = expected(learner,
                    (0, S3, 0.1 * 1),  # keeper 1 at 5: r = 5 - 4, Q(S4, 0) = Q(S3, 0) = 0
                    (1, S1, 0.1 * 9),  # keeper 0 at 9: r = 9 - 0 (its own step), Q(S3, 2) = 0
                    (2, S3, 0.1 * 3),  # end, keeper 0: r = 12 - 9
                    (0, S4, 0.1 * 7))  # end, keeper 1: r = 12 - 5
    np.testing.assert_allclose(learner.weights, want, atol=1e-14)


def test_no_learning_with_alpha_zero():
    learner = Learner("3v2", HAND.replace(alpha=0.0))
    learner.replay([0, 0], [0, 1], [S1, S2], t_end=5, forced=[0, 1])
    assert not learner.weights.any()


def keyed(learner: Learner, *entries) -> dict:
    """{flat index: value} for (action, state, value) entries."""
    return {int(a * NF + f): v for a, s, v in entries for f in tiles(learner, s)}


def assert_traces(learner: Learner, keeper: int, want: dict) -> None:
    got = learner.traces(keeper)
    assert set(got) == set(want)
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=1e-12)


def test_replacing_traces_decay_clear_and_drop():
    learner = Learner("3v2", HAND.replace(alpha=0.0, gamma=0.8, lam=0.5))  # decay gamma * lam = 0.4
    states, actions = [S1, S3, S1, S3, S4], [0, 1, 0, 0, 2]
    want_after = [
        keyed(learner, (0, S1, 1.0)),
        keyed(learner, (0, S1, 0.4), (1, S3, 1.0)),
        keyed(learner, (0, S1, 1.0), (1, S3, 0.4)),  # replaced with 1, not accumulated to 1.16
        keyed(learner, (0, S1, 0.4), (0, S3, 1.0)),  # the other actions' traces in S3 are cleared
        keyed(learner, (0, S1, 0.16), (0, S3, 0.4), (2, S4, 1.0)),
    ]
    for n in range(1, len(states) + 1):
        learner.replay([0] * n, list(range(n)), states[:n], forced=actions[:n])
        assert_traces(learner, 0, want_after[n - 1])
        assert learner.traces(1) == {}
    # holding on in S4: traces keep decaying by 0.4 and are dropped below min_trace = 0.01
    n = 9
    learner.replay([0] * n, list(range(n)), states + [S4] * 4, forced=actions + [2] * 4)
    assert_traces(learner, 0, keyed(learner, (0, S3, 0.4 ** 5), (2, S4, 1.0)))  # 0.16 * 0.4**4 < 0.01: gone


def test_lambda_zero_keeps_only_the_last_step():
    learner = Learner("3v2", HAND.replace(alpha=0.0))
    learner.replay([0, 0, 0], [0, 1, 2], [S1, S3, S4], forced=[0, 1, 2])
    assert_traces(learner, 0, keyed(learner, (2, S4, 1.0)))


@pytest.mark.parametrize("algorithm,want", [
    ("sarsa", lambda lr: keyed(lr, (0, S1, 0.4), (1, S3, 1.0))),
    ("q", lambda lr: keyed(lr, (1, S3, 1.0))),  # Watkins: the non-greedy action cuts the traces
])
def test_watkins_cut_after_an_exploratory_action(algorithm, want):
    learner = Learner("3v2", HAND.replace(algorithm=algorithm, alpha=0.0, gamma=0.8, lam=0.5))
    learner.weights[0, :] = 0.01  # hold is greedy everywhere
    learner.replay([0, 0], [0, 1], [S1, S3], forced=[0, 1])
    assert_traces(learner, 0, want(learner))


def action_counts(config: TDConfig, weights_action: int | None, n: int = 3000) -> np.ndarray:
    learner = Learner("3v2", config.replace(alpha=0.0))
    if weights_action is not None:
        learner.weights[weights_action, tiles(learner, S1)] = 1.0
    actions = learner.replay([0] * n, list(range(n)), [S1] * n, seed=5)
    return np.bincount(actions, minlength=3) / n


def test_greedy_choice_exploration_and_uniform_ties():
    assert action_counts(HAND, 2).tolist() == [0.0, 0.0, 1.0]
    assert action_counts(HAND.replace(algorithm="q"), 1).tolist() == [0.0, 1.0, 0.0]
    explore = action_counts(HAND.replace(epsilon=0.3), 2)  # 0.3 * 2/3 of the choices are not action 2
    assert explore[:2].sum() == pytest.approx(0.2, abs=0.03)
    ties = action_counts(HAND, None)  # all Q equal: uniform
    np.testing.assert_allclose(ties, [1 / 3] * 3, atol=0.04)


def test_defaults_of_table_5_4():
    c = TDConfig()
    assert (c.alpha, c.gamma, c.lam, c.explore_rate, c.n_tilings) == (0.125, 0.85, 0.0, 0.01, 32)
    assert TDConfig(algorithm="q").explore_rate == 0.0  # Algorithm 4 is greedy
    assert TDConfig(algorithm="q").to_dict()["epsilon"] == 0.0
    with pytest.raises(ValueError, match="unknown TD parameter"):
        TDConfig.from_dict({"lambda": 0.5})
    with pytest.raises(ValueError):
        TDConfig(gamma=1.5)
    with pytest.raises(ValueError):
        TDConfig(algorithm="td0")


def test_frozen_hold_weights_replay_the_simulators_hold_episodes():
    """The compiled loop drives the simulator exactly: a learner that always holds (and does not learn)
    plays the same episodes as the 'hold' baseline, because its own draws use a separate stream."""
    learner = Learner("4v3", TDConfig(epsilon=0.0))
    learner.weights[0, :] = 1.0
    outcomes = learner.learn(seed=3, first_episode=10, n_episodes=40, learn=False)
    baseline = evaluate("4v3", "hold", 40, 3, first_episode=10)
    assert np.array_equal(outcomes.hold_cycles, baseline.hold_cycles)
    assert np.array_equal(outcomes.decisions, baseline.decisions)
    assert not outcomes.passes.any()


def test_blocks_can_be_split_anywhere():
    one = Learner("3v2")
    a = one.learn(seed=1, first_episode=0, n_episodes=200)
    two = Learner("3v2")
    b1 = two.learn(seed=1, first_episode=0, n_episodes=70)
    b2 = two.learn(seed=1, first_episode=70, n_episodes=130)
    assert np.array_equal(a.hold_cycles, np.concatenate([b1.hold_cycles, b2.hold_cycles]))
    assert np.array_equal(one.weights, two.weights)
    assert one.weights.any()


def test_weights_of_the_wrong_shape_are_refused():
    with pytest.raises(ValueError, match="must have shape"):
        Learner("4v3", weights=np.zeros((3, 3872)))
