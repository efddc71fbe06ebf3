"""The agent's core, function by function: the Q-table, the policies and the update rules."""

import math

import numpy as np
import pytest
from gymnasium.spaces import Discrete

from qlearn_helpers import (
    QLearnError,
    decay_epsilon,
    double_q_learning_update,
    epsilon_greedy,
    expected_sarsa_update,
    greedy_action,
    initialize_q_table,
    q_learning_update,
    sarsa_update,
)


def test_q_table_is_zeros_states_by_actions():
    q = initialize_q_table(Discrete(48), Discrete(4))
    assert q.shape == (48, 4) and not q.any()
    assert initialize_q_table(16, 4).shape == (16, 4)


def test_greedy_action_takes_the_row_maximum_and_the_first_on_ties():
    q = np.array([[0.0, 3.0, -1.0, 3.0], [-5.0, -4.0, -6.0, -4.5]])
    assert greedy_action(q, 0) == 1
    assert greedy_action(q, 1) == 1


def test_epsilon_zero_is_always_greedy():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(10, 4))
    for _ in range(500):
        s = int(rng.integers(10))
        assert epsilon_greedy(q, s, 0.0, rng) == int(np.argmax(q[s]))


def test_epsilon_one_is_close_to_uniform():
    rng = np.random.default_rng(1)
    q = np.array([[0.0, 10.0, 0.0, 0.0]])
    draws = 20_000
    counts = np.bincount([epsilon_greedy(q, 0, 1.0, rng) for _ in range(draws)], minlength=4)
    sigma = math.sqrt(draws * 0.25 * 0.75)
    assert np.all(np.abs(counts - draws / 4) < 4 * sigma), counts


def test_epsilon_half_picks_greedy_five_eighths_of_the_time():
    rng = np.random.default_rng(2)
    q = np.array([[0.0, 0.0, 7.0, 0.0]])
    draws = 20_000
    greedy = sum(epsilon_greedy(q, 0, 0.5, rng) == 2 for _ in range(draws))
    assert abs(greedy / draws - (0.5 + 0.5 / 4)) < 4 * math.sqrt(0.625 * 0.375 / draws)




def test_decay_epsilon_hand_computed_values():
    assert decay_epsilon(0, 0.05, 1.0, 0.0005) == pytest.approx(1.0)
    assert decay_epsilon(1000, 0.05, 1.0, 0.0005) == pytest.approx(0.05 + 0.95 * 0.6065306597)
    assert decay_epsilon(10_000, 0.05, 1.0, 0.0005) == pytest.approx(0.05 + 0.95 * 0.0067379470)
    assert decay_epsilon(123, 0.1, 0.1, 0.3) == pytest.approx(0.1)


def test_decay_epsilon_falls_monotonically_towards_the_minimum():
    values = [decay_epsilon(e, 0.05, 1.0, 0.0005) for e in range(0, 20_000, 500)]
    assert all(a > b for a, b in zip(values, values[1:], strict=False))
    assert 0.05 < values[-1] < 0.051
    assert decay_epsilon(100_000, 0.05, 1.0, 0.0005) >= 0.05




def test_greedy_path_follows_the_table_and_stops_at_the_end_or_at_a_loop():
    from qlearn_helpers import make_env, transition_table
    from qlearn_helpers.course.experiments import greedy_path, loops

    model = transition_table(make_env())
    safe = np.zeros((48, 4))
    safe[36, 0], safe[24:35, 1], safe[35, 2] = 1.0, 1.0, 1.0
    path = greedy_path(safe, model)
    assert path == [36, *range(24, 36), 47] and not loops(path)
    assert greedy_path(np.zeros((48, 4)), model) == [36, 24, 12, 0, 0]  # "up" into the wall
    edge = np.zeros((48, 4))
    edge[36, 1] = 1.0  # into the cliff: back to the start
    assert greedy_path(edge, model) == [36, 36] and loops([36, 36])
    assert len(greedy_path(safe, model, max_steps=5)) == 6


def test_q_table_check_names_what_is_wrong():
    from qlearn_helpers import make_env
    from qlearn_helpers.errors import check_q_table

    cliff = make_env()
    q = np.zeros((48, 4))
    assert check_q_table(q, cliff) is q
    with pytest.raises(QLearnError, match="numpy array"):
        check_q_table([[0.0] * 4] * 48, cliff)
    with pytest.raises(QLearnError, match=r"Qtables must have shape \(runs, 48, 4\)"):
        check_q_table(np.zeros((48, 4)), cliff, name="Qtables", stacked=True)
    with pytest.raises(QLearnError, match=r"\(48, 4\) \(states, actions\) for CliffWalking-v1, got \(16,"):
        check_q_table(np.zeros((16, 4)), cliff)
    with pytest.raises(QLearnError, match="dtype int64"):
        check_q_table(np.zeros((48, 4), dtype=np.int64), cliff)



def table():
    """State 36 (start) with Q[36, 0] = -2; state 24 above it with values -1, -2, -0.5, -3."""
    q = np.zeros((48, 4))
    q[36, 0] = -2.0
    q[24] = [-1.0, -2.0, -0.5, -3.0]
    return q


def test_q_learning_worked_example():
    # target = -1 + 0.95 * max(-1, -2, -0.5, -3) = -1.475; error = -1.475 - (-2) = 0.525
    q = table()
    td = q_learning_update(q, 36, 0, -1, 24, False, 0.7, 0.95)
    assert td == pytest.approx(0.525)
    assert q[36, 0] == pytest.approx(-2 + 0.7 * 0.525)  # -1.6325
    q[36, 0] = 0.0
    assert np.count_nonzero(q != table()) == 1, "only Q[state, action] may change"


def test_no_bootstrap_from_a_terminal_state():
    q = table()
    q[47] = [50.0, 50.0, 50.0, 50.0]  # a terminal row that (wrongly) holds values
    td = q_learning_update(q, 36, 0, -1, 47, True, 0.5, 0.95)
    assert td == pytest.approx(-1 - (-2))
    assert q[36, 0] == pytest.approx(-1.5)


def test_sarsa_uses_the_action_taken_not_the_best():
    q = table()
    td = sarsa_update(q, 36, 0, -1, 24, 3, False, 0.7, 0.95)  # next action 3 has value -3
    assert td == pytest.approx(-1 + 0.95 * -3 + 2)
    assert sarsa_update(table(), 36, 0, -1, 24, 3, True, 0.7, 0.95) == pytest.approx(1.0)


def test_expected_sarsa_averages_under_epsilon_greedy():
    # epsilon 0.1: 0.025 on each action plus 0.9 on the greedy one (-0.5) -> expectation -0.6125
    q = table()
    td = expected_sarsa_update(q, 36, 0, -1, 24, False, 0.7, 0.95, 0.1)
    assert td == pytest.approx(-1 + 0.95 * -0.6125 + 2)
    # with epsilon 0 it is exactly Q-learning
    assert expected_sarsa_update(table(), 36, 0, -1, 24, False, 0.7, 0.95, 0.0) == pytest.approx(0.525)


def test_double_q_learning_values_a_s_choice_with_b():
    a, b = table(), np.zeros((48, 4))
    b[24] = [10.0, 20.0, 30.0, 40.0]
    # A's best action in state 24 is 2 (-0.5); B values it at 30: target -1 + 0.95 * 30 = 27.5
    td = double_q_learning_update(a, b, 36, 0, -1, 24, False, 0.5, 0.95)
    assert td == pytest.approx(27.5 + 2)
    assert a[36, 0] == pytest.approx(-2 + 0.5 * 29.5)
    a[36, 0] = -2.0
    np.testing.assert_array_equal(a, table())  # nothing else in A changed
    assert b[24].tolist() == [10.0, 20.0, 30.0, 40.0] and not b[36].any()  # B only read


def test_double_q_learning_breaks_ties_to_the_lowest_action_and_stops_at_the_end():
    a, b = np.zeros((2, 3)), np.zeros((2, 3))
    a[1] = [1.0, 4.0, 4.0]
    b[1] = [7.0, 5.0, 6.0]
    assert double_q_learning_update(a, b, 0, 0, 0.0, 1, False, 1.0, 1.0) == 5.0
    assert double_q_learning_update(np.zeros((2, 3)), b, 0, 0, 2.0, 1, True, 1.0, 1.0) == 2.0


def test_undiscounted_update_and_full_step():
    q = table()
    q_learning_update(q, 36, 0, -1, 24, False, 1.0, 0.0)
    assert q[36, 0] == -1.0

