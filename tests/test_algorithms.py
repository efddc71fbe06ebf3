"""The table of algorithms: each entry's vector future agrees with its scalar rule, and the coin is fair."""

import itertools

import numpy as np
import pytest
from references import coins

from qlearn_helpers import QLearnError
from qlearn_helpers.algorithms import ALGORITHMS, check_algorithm, coin_generator


def scalar_target(alg, row, other_row, reward, terminated, gamma, epsilon, next_action):
    """The target of alg's scalar rule, read off as its TD error from Q[0, 0] = 0 with a full step."""
    q, other = np.zeros((2, len(row))), np.zeros((2, len(row)))
    q[1], other[1] = row, other_row  # state 0 -> state 1
    tables = (q,) if alg.n_tables == 1 else (q, other)
    return alg.update(*tables, state=0, action=0, reward=reward, new_state=1, terminated=terminated,
                      learning_rate=1.0, discount_factor=gamma, **alg.extra(next_action, epsilon))


@pytest.mark.parametrize("name", ALGORITHMS)
def test_vector_future_gives_exactly_the_scalar_rules_target(name):
    alg = ALGORITHMS[name]
    rng = np.random.default_rng(0)
    n = 60
    rows, other = rng.normal(size=(n, 5)), rng.normal(size=(n, 5))
    rows[:10, 1] = rows[:10, 3] = rows[:10].max(axis=1) + 1  # tied maxima: broken towards the lowest action
    reward, terminated = rng.normal(size=n), rng.random(n) < 0.3
    next_action, eps, gamma = rng.integers(5, size=n), 0.2, 0.9
    future = alg.future(rows, other, next_action, eps)
    vector = reward + gamma * np.where(terminated, 0.0, future)
    scalar = [scalar_target(alg, rows[i], other[i], reward[i], terminated[i], gamma, eps, next_action[i])
              for i in range(n)]
    np.testing.assert_array_equal(vector, scalar)


def test_targets_differ_as_the_table_says():
    rows, other = np.array([[1.0, 5.0, 2.0, 0.0]]), np.array([[9.0, -3.0, 4.0, 7.0]])
    future = {name: alg.future(rows, other, np.array([2]), 0.2)[0] for name, alg in ALGORITHMS.items()}
    assert future["q_learning"] == 5.0
    assert future["sarsa"] == 2.0  # the next action taken
    assert future["expected_sarsa"] == pytest.approx(0.05 * 8 + 0.8 * 5)
    assert future["double_q_learning"] == -3.0  # the other table's value of this table's best action


def test_the_table_lists_the_course_algorithms_in_order():
    assert list(ALGORITHMS) == ["q_learning", "sarsa", "expected_sarsa", "double_q_learning"]
    assert [a.name for a in ALGORITHMS.values() if a.on_policy] == ["sarsa"]
    assert check_algorithm("sarsa") is ALGORITHMS["sarsa"]
    for bad in ("dqn", None, 3):
        with pytest.raises(QLearnError, match="algorithm must be one of q_learning, sarsa"):
            check_algorithm(bad)


def test_coin_is_fair_and_each_run_flips_its_own():
    n = 40_000
    flips = np.array(list(itertools.islice(coins(0), n)), dtype=float)
    other = np.array(list(itertools.islice(coins(0, run=1), n)), dtype=float)
    limit = 4.5 * 0.5 / np.sqrt(n)
    assert abs(flips.mean() - 0.5) < limit
    assert abs((flips == other).mean() - 0.5) < limit  # runs flip their own coins
    assert coin_generator(0).random() == np.random.default_rng([0, 0, 1]).random()
