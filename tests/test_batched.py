import numpy as np
import pytest

from qlearn_helpers import Config, QLearnError, evaluate_agent, make_env, train
from qlearn_helpers.oracle import value_iteration
from qlearn_helpers.batched import evaluate_many, td_targets, train_many
from qlearn_helpers.policies import action_probabilities
from qlearn_helpers.updates import ALGORITHMS, expected_sarsa_update, q_learning_update, sarsa_update

BOOK = Config(n_training_episodes=100, learning_rate=0.5, discount_factor=1.0, min_epsilon=0.1,
              max_epsilon=0.1, decay_rate=0.0, max_steps=500)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_vector_targets_equal_the_scalar_update_rules(algorithm):
    rng = np.random.default_rng(0)
    n = 50
    rows = rng.normal(size=(n, 4))
    reward, terminated = rng.normal(size=n), rng.random(n) < 0.3
    next_action, eps, gamma = rng.integers(4, size=n), 0.2, 0.9
    got = td_targets(algorithm, rows, reward, terminated, gamma, eps, next_action)
    for i in range(n):
        q = np.zeros((2, 4))
        q[1] = rows[i]  # state 0 -> state 1, with Q[0, 0] = 0 so the TD error equals the target
        if algorithm == "sarsa":
            td = sarsa_update(q, 0, 0, reward[i], 1, next_action[i], terminated[i], 1.0, gamma)
        elif algorithm == "expected_sarsa":
            td = expected_sarsa_update(q, 0, 0, reward[i], 1, terminated[i], 1.0, gamma, eps)
        else:
            td = q_learning_update(q, 0, 0, reward[i], 1, terminated[i], 1.0, gamma)
        assert got[i] == pytest.approx(td)


def test_expected_target_uses_the_epsilon_greedy_probabilities():
    rows = np.array([[1.0, 5.0, 2.0, 0.0]])
    target = td_targets("expected_sarsa", rows, np.array([0.0]), np.array([False]), 1.0, 0.2, None)
    assert target[0] == pytest.approx(action_probabilities(rows, 0, 0.2) @ rows[0])


def test_same_seed_same_result_other_seed_differs():
    a = train_many("CliffWalking-v1", BOOK, 5, seed=3)
    b = train_many("CliffWalking-v1", BOOK, 5, seed=3)
    np.testing.assert_array_equal(a.Qtables, b.Qtables)
    np.testing.assert_array_equal(a.episode_returns, b.episode_returns)
    c = train_many("CliffWalking-v1", BOOK, 5, seed=4)
    assert not np.array_equal(a.episode_returns, c.episode_returns)


def test_runs_are_independent_and_keep_the_rules():
    r = train_many("CliffWalking-v1", BOOK.replace(max_steps=60), 40, seed=0)
    assert r.Qtables.shape == (40, 48, 4) and r.episode_returns.shape == (40, 100)
    assert r.episode_lengths.min() >= 13 and r.episode_lengths.max() <= 60
    falls = (r.episode_lengths + r.episode_returns) / -99  # -1 a step, -100 instead for a fall
    np.testing.assert_allclose(falls, np.round(falls))
    assert len({row.tobytes() for row in r.episode_returns}) == 40


def block_means(returns, size):
    """Per run, mean return of each block of `size` episodes: runs x blocks."""
    n_runs, n_episodes = returns.shape
    return returns[:, : n_episodes // size * size].reshape(n_runs, -1, size).mean(axis=2)


@pytest.mark.parametrize("algorithm, config", [
    ("q_learning", BOOK), ("sarsa", BOOK), ("expected_sarsa", BOOK),
    ("q_learning", Config(n_training_episodes=150, decay_rate=0.01)),
])
def test_statistics_agree_with_train(algorithm, config):
    env = make_env()
    single = np.array([train(env, config.replace(seed=s), progress=False, algorithm=algorithm)
                       .episode_returns for s in range(24)])
    many = train_many("CliffWalking-v1", config, 300, algorithm=algorithm, seed=1).episode_returns
    a, b = block_means(single, 25), block_means(many, 25)
    se = np.sqrt(a.var(axis=0, ddof=1) / len(a) + b.var(axis=0, ddof=1) / len(b))
    z = np.abs(a.mean(axis=0) - b.mean(axis=0)) / se
    assert np.all(z < 4.5), (a.mean(axis=0), b.mean(axis=0), z)


def test_greedy_evaluation_agrees_with_evaluate_agent_on_a_slippery_lake():
    q, _ = value_iteration(make_env("FrozenLake-v1"), 0.99)
    wins_single = evaluate_agent(make_env("FrozenLake-v1"), 100, 1500, q, list(range(1500)))[0]
    wins_many = evaluate_many("FrozenLake-v1", q, 20_000, 100, seed=2).mean()
    se = np.sqrt(wins_many * (1 - wins_many) / 1500)
    assert 0.5 < wins_many < 0.9 and abs(wins_single - wins_many) < 4.5 * se, (wins_single, wins_many)


def test_slippery_cliff_trains_and_stays_within_the_step_cap():
    r = train_many("CliffWalkingSlippery-v1", Config(n_training_episodes=30, max_steps=80), 8)
    assert r.episode_lengths.max() <= 80 and r.Qtables.any()


def test_q_learning_learns_the_optimum_in_every_run():
    r = train_many("CliffWalking-v1", Config(n_training_episodes=300), 50, seed=0)
    assert np.all(evaluate_many("CliffWalking-v1", r.Qtables, 1, 99) == -13)


def test_bad_arguments_are_refused():
    with pytest.raises(QLearnError, match="n_runs"):
        train_many("CliffWalking-v1", BOOK, 0)
    with pytest.raises(QLearnError, match="algorithm"):
        train_many("CliffWalking-v1", BOOK, 2, algorithm="td_lambda")
    with pytest.raises(QLearnError, match="CliffWalking-v1"):
        train_many("CliffWalking-v0", BOOK, 2)
