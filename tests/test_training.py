import math

import gymnasium as gym
import numpy as np
import pytest

from qlearn_helpers import Config, QLearnError, evaluate_agent, train


def reference_q_learning(config):
    """Q-learning written from scratch over CliffWalking's own model, drawing randomness as train() does."""
    model = gym.make("CliffWalking-v1").unwrapped.P
    q = [[0.0] * 4 for _ in range(48)]
    rng = np.random.default_rng(config.seed)

    def choose(state, eps):
        if rng.random() < eps:
            return int(rng.integers(4))
        return q[state].index(max(q[state]))

    returns = []
    for episode in range(config.n_training_episodes):
        eps = config.min_epsilon + (config.max_epsilon - config.min_epsilon) * math.exp(
            -config.decay_rate * episode)
        state, total = 36, 0.0
        action = choose(state, eps)
        for _ in range(config.max_steps):
            _, new_state, reward, done = model[state][action][0]
            target = reward if done else reward + config.discount_factor * max(q[new_state])
            q[state][action] += config.learning_rate * (target - q[state][action])
            total += reward
            action, state = choose(new_state, eps), new_state
            if done:
                break
        returns.append(total)
    return np.array(q), np.array(returns)


def test_train_matches_an_independent_reference(cliff):
    config = Config(n_training_episodes=60, max_steps=40, seed=7)
    result = train(cliff, config, progress=False)
    q, returns = reference_q_learning(config)
    np.testing.assert_allclose(result.Qtable, q, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(result.episode_returns, returns)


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


def test_ctrl_c_keeps_what_was_learned(cliff):
    config = Config(n_training_episodes=10_000, max_steps=50)
    result = train(InterruptAfter(cliff, 2_000), config, progress=False)
    assert result.interrupted
    assert len(result.training_error) == 2_000  # every step before the interrupt was learned from
    assert 0 < len(result.episode_returns) < 10_000
    assert len(result.episode_returns) == len(result.epsilons)
    assert result.Qtable.any()
