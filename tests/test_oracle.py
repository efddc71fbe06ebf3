import numpy as np
import pytest

from qlearn_helpers import Config, make_env, train, transition_table
from qlearn_helpers.course.experiments import greedy_path
from qlearn_helpers.course.oracle import value_iteration


def test_cliff_optimum_by_hand():
    Q, V = value_iteration(make_env(), 1.0)
    assert V[36] == pytest.approx(-13) and V[35] == pytest.approx(-1)
    assert Q[36, 1] == pytest.approx(-100 + V[36])  # into the cliff, back to start
    Q, V = value_iteration(make_env(), 0.95)
    assert V[36] == pytest.approx(-(1 - 0.95 ** 13) / 0.05)


def test_frozen_lake_without_slipping_by_hand():
    _, V = value_iteration(make_env("FrozenLake-v1", is_slippery=False), 0.9)
    assert V[0] == pytest.approx(0.9 ** 5)  # 6 moves; the reward of 1 comes on the last one


def test_optimal_values_are_a_fixed_point_of_the_bellman_equation():
    env = make_env("CliffWalkingSlippery-v1")
    t = transition_table(env)
    Q, V = value_iteration(env, 0.9)
    future = np.where(t.terminated, 0.0, V[t.next_state])
    np.testing.assert_allclose(Q, (t.prob * (t.reward + 0.9 * future)).sum(axis=2), atol=1e-8)
    np.testing.assert_allclose(V, Q.max(axis=1))


def test_learned_values_on_the_optimal_path_match_q_star():
    env = make_env()
    config = Config(n_training_episodes=1_500)
    Q_star, _ = value_iteration(env, config.discount_factor)
    path = greedy_path(Q_star, transition_table(env))
    assert len(path) == 14
    learned = train(env, config, progress=False).Qtable
    pairs = [(s, int(np.argmax(Q_star[s]))) for s in path[:-1]]
    error = max(abs(learned[s, a] - Q_star[s, a]) for s, a in pairs)
    assert error < 1e-6


def test_greedy_return_is_exact_by_hand_and_agrees_with_sampling():
    from qlearn_helpers.course.many_runs import evaluate_many
    from qlearn_helpers.course.oracle import greedy_return

    Q, _ = value_iteration(make_env(), 1.0)
    assert greedy_return(make_env(), Q, 99) == pytest.approx(-13)
    falls = np.zeros((48, 4))
    falls[36, 1] = 1
    assert greedy_return(make_env(), falls, 20) == pytest.approx(-2000)
    lake = make_env("FrozenLake-v1")
    Q, _ = value_iteration(lake, 0.99)
    exact = greedy_return(lake, Q, 100)
    sampled = evaluate_many("FrozenLake-v1", Q, 40_000, 100, seed=3).mean()
    assert 0.7 < exact < 0.8 and abs(exact - sampled) < 4.5 * np.sqrt(exact * (1 - exact) / 40_000)


def test_greedy_return_refuses_another_worlds_table():
    from qlearn_helpers import QLearnError
    from qlearn_helpers.course.oracle import greedy_return

    for bad in (np.zeros((16, 4)), np.zeros((48, 5)), np.zeros((48, 4), dtype=int), np.full((48, 4), np.nan)):
        with pytest.raises(QLearnError, match="Qtable"):
            greedy_return(make_env(), bad, 99)
    with pytest.raises(QLearnError, match="max_steps"):
        greedy_return(make_env(), np.zeros((48, 4)), 10**30)
