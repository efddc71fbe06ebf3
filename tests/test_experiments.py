"""The reproduction of Sutton & Barto's cliff-walking comparison agrees with the book."""

import numpy as np
import pytest
from references import maximization_bias_lefts

from qlearn_helpers import make_env, transition_table
from qlearn_helpers.course.experiments import (
    BOOK_CLIFF,
    alpha_sweep,
    common_greedy_paths,
    compare_algorithms,
    evaluate_runs,
    greedy_path,
    grid_sweep,
    left_share,
    looping_runs,
    maximization_bias,
    student_t_95,
)
from qlearn_helpers.course.many_runs import evaluate_many, train_many


@pytest.fixture(scope="module")
def book():
    return compare_algorithms("CliffWalking-v1", BOOK_CLIFF, n_runs=100, seed=0)


def test_online_rewards_match_example_6_6(book):
    # The book's figure: SARSA near -25, Q-learning near -50 once learning has settled.
    late = {alg: r.episode_returns[:, 100:].mean() for alg, r in book.items()}
    assert -60 < late["q_learning"] < -40
    assert -32 < late["sarsa"] < -20
    assert late["expected_sarsa"] > late["sarsa"] > late["q_learning"]


def test_q_learning_takes_the_edge_and_sarsa_the_safe_path(book):
    model = transition_table(make_env())
    paths = {alg: greedy_path(r.Qtables.mean(axis=0), model) for alg, r in book.items()}
    assert len(paths["q_learning"]) - 1 == 13 and 25 in paths["q_learning"]  # row 2, by the edge
    assert len(paths["sarsa"]) - 1 > 13 and not set(range(25, 35)) & set(paths["sarsa"])
    assert max(r.episode_lengths.max() for r in book.values()) < BOOK_CLIFF.max_steps  # cap never hit


def test_expected_sarsa_is_best_across_step_sizes():
    sweep = alpha_sweep("CliffWalking-v1", BOOK_CLIFF.replace(n_training_episodes=100), [0.3, 0.9],
                        n_runs=30)
    assert np.all(sweep["expected_sarsa"] > sweep["q_learning"])
    assert sweep["expected_sarsa"][1] > sweep["expected_sarsa"][0]


def test_grid_sweep_scores_the_greedy_policy_and_keeps_the_training_reward():
    sweep = grid_sweep("CliffWalking-v1", BOOK_CLIFF.replace(n_training_episodes=200, max_steps=200),
                       [0.5], [0.01, 0.4], n_runs=10)
    assert sweep.greedy.shape == sweep.training.shape == (1, 2) and sweep.epsilons == (0.01, 0.4)
    # Exploring costs reward while training, but the greedy policy learned is fine either way.
    assert sweep.training[0, 0] > sweep.training[0, 1]
    assert sweep.greedy[0, 1] > sweep.training[0, 1] and sweep.greedy[0, 1] >= -17
    many = train_many("CliffWalking-v1", BOOK_CLIFF.replace(
        n_training_episodes=200, max_steps=200, min_epsilon=0.4, max_epsilon=0.4), 10, seed=0)
    assert sweep.greedy[0, 1] == evaluate_many("CliffWalking-v1", many.Qtables, 1, 200, seed=0).mean()


def test_common_paths_and_the_share_of_looping_runs(book):
    model = transition_table(make_env())
    paths = common_greedy_paths(book["q_learning"].Qtables, model)
    path, share = paths[0]
    assert len(path) - 1 == 13 and 25 in path and share > 0.5  # most runs: along the edge
    shares = [s for _, s in paths]
    assert sum(shares) <= 1 and shares == sorted(shares, reverse=True)
    safe = np.zeros((48, 4))
    safe[36, 0], safe[24:35, 1], safe[35, 2] = 1.0, 1.0, 1.0
    tables = np.stack([safe, safe, safe, np.zeros((48, 4))])  # the last one walks up into the wall
    assert looping_runs(tables, model).tolist() == [False, False, False, True]
    assert common_greedy_paths(tables, model, top=5) == [
        ([36, *range(24, 36), 47], 0.75), ([36, 24, 12, 0, 0], 0.25)]


def test_evaluate_runs_interval_contains_the_mean_and_narrows_with_more_runs():
    from qlearn_helpers.course.oracle import value_iteration

    Q, _ = value_iteration(make_env("FrozenLake-v1"), 0.99)
    few = evaluate_runs("FrozenLake-v1", np.stack([Q] * 4), 200, 100, seed=0)
    many = evaluate_runs("FrozenLake-v1", np.stack([Q] * 64), 200, 100, seed=0)
    for s in (few, many):
        assert s["ci95"][0] <= s["mean"] <= s["ci95"][1]
    assert many["ci95"][1] - many["ci95"][0] < few["ci95"][1] - few["ci95"][0]


@pytest.mark.parametrize("df, printed", [(1, 12.706), (4, 2.776), (9, 2.262), (30, 2.042), (120, 1.980)])
def test_student_t_95_matches_the_printed_table(df, printed):
    """Values from the NIST/SEMATECH e-Handbook of Statistical Methods, table 1.3.6.7.2."""
    assert student_t_95(df) == pytest.approx(printed, abs=6e-4)


def test_an_interval_from_10_runs_uses_t_not_the_normal_1_96():
    from qlearn_helpers.course.oracle import value_iteration

    Q, _ = value_iteration(make_env("FrozenLake-v1"), 0.99)
    Qtables = np.stack([Q] * 5 + [np.zeros_like(Q)] * 5)  # about 0.74 and exactly 0: a wide spread
    summary = evaluate_runs("FrozenLake-v1", Qtables, 20, 100, seed=0)
    returns = evaluate_many("FrozenLake-v1", Qtables, 20, 100, seed=0).mean(axis=1)
    half = (summary["ci95"][1] - summary["ci95"][0]) / 2
    assert half > 0.1
    assert half == pytest.approx(2.262 * returns.std(ddof=1) / np.sqrt(10), rel=1e-3)


@pytest.fixture(scope="module")
def figure_6_5():
    return maximization_bias(n_runs=3_000, seed=0)


def block_means(lefts, size=25):
    """Per run, the share of left in each block of `size` episodes: runs x blocks."""
    return lefts.reshape(len(lefts), -1, size).mean(axis=2)


@pytest.mark.parametrize("algorithm", ["q_learning", "double_q_learning"])
def test_figure_6_5_agrees_with_a_direct_simulation(figure_6_5, algorithm):
    ours = block_means(figure_6_5[algorithm].episode_lengths == 2)
    theirs = block_means(maximization_bias_lefts(1_000, algorithm, seed=1))
    se = np.sqrt(ours.var(axis=0, ddof=1) / len(ours) + theirs.var(axis=0, ddof=1) / len(theirs))
    z = np.abs(ours.mean(axis=0) - theirs.mean(axis=0)) / se
    assert np.all(z < 4.5), (ours.mean(axis=0), theirs.mean(axis=0))


def test_figure_6_5_shows_the_maximization_bias(figure_6_5):
    q, double = left_share(figure_6_5["q_learning"]), left_share(figure_6_5["double_q_learning"])
    n = 3_000
    assert abs(q[0] - 0.5) < 4.5 * np.sqrt(0.25 / n) and abs(double[0] - 0.5) < 4.5 * np.sqrt(0.25 / n)
    # The book: Q-learning goes left much more often than right at first, and always
    # significantly more often than the 5 % that exploration alone gives ...
    assert q[9:30].mean() > 0.8 and q[-50:].mean() > 0.08
    # ... while Double Q-learning is essentially unaffected: it falls towards 5 %.
    assert double[9:30].mean() < 0.5 and 0.05 < double[-50:].mean() < 0.09
    assert np.all(block_means(q[None, 25:], 25) > block_means(double[None, 25:], 25))


def test_lowest_index_ties_send_the_first_episodes_left():
    first = maximization_bias(n_runs=2_000, ties="lowest", seed=0)
    for result in first.values():
        assert abs(left_share(result)[0] - 0.95) < 4.5 * np.sqrt(0.95 * 0.05 / 2_000)
