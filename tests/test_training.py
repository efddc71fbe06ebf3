import gymnasium as gym
import numpy as np
import pytest
from references import tabular_control

from qlearn_helpers import Config, QLearnError, evaluate_agent, train
from qlearn_helpers.tabular import q_learning_update, sarsa_update


@pytest.mark.parametrize("algorithm, config", [
    ("q_learning", Config(n_training_episodes=60, max_steps=40, seed=7)),
    ("double_q_learning", Config(n_training_episodes=60, max_steps=40, seed=7)),
    ("double_q_learning", Config(n_training_episodes=80, max_steps=60, seed=3, learning_rate=0.3,
                                 decay_rate=0.02, initial_value=-2.0)),
])
def test_train_matches_an_independent_reference_exactly(cliff, algorithm, config):
    result = train(cliff, config, progress=False, algorithm=algorithm)
    q, returns = tabular_control(config, algorithm)
    np.testing.assert_array_equal(result.Qtable, q)
    np.testing.assert_array_equal(result.episode_returns, returns)


def test_double_q_learning_keeps_two_tables_and_returns_their_mean(cliff):
    config = Config(n_training_episodes=100)
    given = np.zeros((48, 4))
    result = train(cliff, config, given, progress=False, algorithm="double_q_learning")
    a, b = result.tables
    assert result.Qtable is given and not np.array_equal(a, b)
    np.testing.assert_array_equal(result.Qtable, (a + b) / 2)
    steps = len(result.training_error)
    changed = np.count_nonzero(a) + np.count_nonzero(b)
    assert 0 < changed <= steps  # each step updates one cell of one table


def test_update_replaces_the_algorithms_rule(cliff):
    config = Config(n_training_episodes=30, max_steps=50)
    calls = []

    def spy(Qtable, **transition):
        calls.append(transition)
        return q_learning_update(Qtable, **transition)

    mine = train(cliff, config, progress=False, update=spy)
    package = train(cliff, config, progress=False)
    np.testing.assert_array_equal(mine.Qtable, package.Qtable)
    assert len(calls) == len(mine.training_error) == package.episode_lengths.sum()

    def never_learns(Qtable, state, action, reward, new_state, new_action, terminated, learning_rate,
                     discount_factor):
        return 0.0

    assert not train(cliff, config, progress=False, algorithm="sarsa", update=never_learns).Qtable.any()
    assert train(cliff, config, progress=False, algorithm="sarsa", update=sarsa_update).Qtable.any()


@pytest.mark.parametrize("update", [
    "sarsa", q_learning_update,  # not a function; a function without new_action
    lambda Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma: 0.0,
])
def test_an_update_that_cannot_take_the_rules_arguments_is_refused_before_training(cliff, update):
    with pytest.raises(QLearnError, match=r"update must take the arguments of sarsa_update: \(Qtable, "
                                          r"state, action, reward, new_state, new_action, terminated"):
        train(InterruptAfter(cliff, 0), Config(n_training_episodes=5), progress=False, algorithm="sarsa",
              update=update)


def test_after_300_episodes_the_greedy_policy_scores_the_optimum(cliff):
    config = Config(n_training_episodes=300)
    result = train(cliff, config, progress=False)
    assert evaluate_agent(cliff, config.max_steps, 10, result.Qtable, None) == (-13.0, 0.0)


def test_same_seed_same_table_and_curves_other_seed_differs(cliff):
    config = Config(n_training_episodes=200, seed=3)
    a, b = train(cliff, config, progress=False), train(cliff, config, progress=False)
    np.testing.assert_array_equal(a.Qtable, b.Qtable)
    np.testing.assert_array_equal(a.episode_returns, b.episode_returns)
    np.testing.assert_array_equal(a.training_error, b.training_error)
    c = train(cliff, config.replace(seed=4), progress=False)
    assert not np.array_equal(a.Qtable, c.Qtable)


def test_result_series_fit_together(cliff):
    config = Config(n_training_episodes=50, max_steps=30)
    r = train(cliff, config, progress=False)
    assert len(r.episode_returns) == len(r.episode_lengths) == len(r.epsilons) == 50
    assert r.episode_lengths.max() <= 30
    assert len(r.training_error) == r.episode_lengths.sum()
    assert r.epsilons[0] == 1.0 and np.all(np.diff(r.epsilons) < 0)
    # every step costs -1, and each fall into the cliff costs 99 more
    falls = (r.episode_lengths + r.episode_returns) / -99
    np.testing.assert_allclose(falls, np.round(falls))


def test_given_q_table_is_trained_further_in_place(cliff):
    config = Config(n_training_episodes=20)
    q = np.zeros((48, 4))
    result = train(cliff, config, q, progress=False)
    assert result.Qtable is q and q.any()


def test_wrong_q_table_shape_is_refused(cliff):
    with pytest.raises(QLearnError, match=r"shape \(48, 4\).*got \(16, 4\)"):
        train(cliff, Config(n_training_episodes=5), np.zeros((16, 4)), progress=False)


def test_unknown_algorithm_is_refused(cliff):
    with pytest.raises(QLearnError, match="algorithm must be one of q_learning, sarsa, expected_sarsa"):
        train(cliff, Config(n_training_episodes=5), progress=False, algorithm="dqn")


class InterruptAfter(gym.Wrapper):
    """Raises KeyboardInterrupt at the n-th step, as Ctrl-C would."""

    def __init__(self, env, n):
        super().__init__(env)
        self.left = n

    def step(self, action):
        self.left -= 1
        if self.left < 0:
            raise KeyboardInterrupt
        return self.env.step(action)


def assert_consistent(result):
    n = len(result.episode_returns)
    assert len(result.episode_lengths) == len(result.epsilons) == n
    assert len(result.training_error) == result.episode_lengths.sum()


def test_ctrl_c_keeps_what_was_learned(cliff):
    config = Config(n_training_episodes=10_000, max_steps=50)
    full = train(cliff, config.replace(n_training_episodes=200), progress=False)
    result = train(InterruptAfter(cliff, 2_000), config, progress=False)
    assert result.interrupted and result.Qtable.any()
    assert_consistent(result)
    n = len(result.episode_returns)
    assert 0 < n < 10_000 and 2_000 - 50 < result.episode_lengths.sum() <= 2_000
    # the finished episodes are exactly those of an uninterrupted run
    np.testing.assert_array_equal(result.episode_returns, full.episode_returns[:n])
    np.testing.assert_array_equal(result.training_error, full.training_error[:len(result.training_error)])


@pytest.mark.parametrize("algorithm", ["q_learning", "sarsa", "double_q_learning"])
def test_ctrl_c_at_any_step_leaves_a_consistent_result(cliff, algorithm):
    config = Config(n_training_episodes=40, max_steps=30)
    for k in range(0, 160, 7):
        result = train(InterruptAfter(cliff, k), config, progress=False, algorithm=algorithm)
        assert result.interrupted
        assert_consistent(result)


class InterruptingUpdate:
    """Q-learning's rule, raising KeyboardInterrupt at its k-th call: after the step was counted."""

    def __init__(self, k):
        self.left = k

    def __call__(self, Qtable, **transition):
        self.left -= 1
        if self.left < 0:
            raise KeyboardInterrupt
        return q_learning_update(Qtable, **transition)


def test_ctrl_c_inside_an_update_leaves_a_consistent_result(cliff):
    config = Config(n_training_episodes=40, max_steps=30)
    for k in range(0, 160, 5):
        result = train(cliff, config, progress=False, update=InterruptingUpdate(k))
        assert result.interrupted
        assert_consistent(result)
        assert len(result.training_error) <= k
