"""BinObservation against numpy's own digitize/ravel_multi_index, and make_env's binned worlds."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from qlearn_helpers import Config, QLearnError, evaluate_agent, make_env, train
from qlearn_helpers.binning import CARTPOLE_RANGES, BinObservation
from qlearn_helpers.config import MAX_CELLS


def reference_cell(observation, bins, ranges):
    """The cell by np.digitize over np.linspace edges, combined by np.ravel_multi_index."""
    index = [int(np.digitize(x, np.linspace(lo, hi, n + 1)[1:-1]))
             for x, n, (lo, hi) in zip(observation, bins, ranges)]
    return int(np.ravel_multi_index(index, bins))


@pytest.fixture
def cartpole():
    env = gym.make("CartPole-v1")
    yield env
    env.close()


@pytest.mark.parametrize("bins", [(1, 1, 6, 3), (3, 3, 6, 3), (7, 2, 5, 4), (10, 10, 10, 10)])
def test_cells_match_digitize_and_ravel_multi_index(cartpole, bins):
    env = BinObservation(cartpole, bins, CARTPOLE_RANGES)
    rng = np.random.default_rng(0)
    wide = np.array([hi for _, hi in CARTPOLE_RANGES]) * 1.5  # some values fall outside the ranges
    for observation in rng.uniform(-wide, wide, size=(2_000, 4)):
        assert env.cell(observation) == reference_cell(observation, bins, CARTPOLE_RANGES)
    assert env.observation_space == spaces.Discrete(int(np.prod(bins)))


def test_values_on_an_edge_go_up_and_values_outside_go_to_the_edge_bins(cartpole):
    env = BinObservation(cartpole, (4, 1, 1, 1), [(0, 4), (-1, 1), (-1, 1), (-1, 1)])
    cells = [env.cell([x, 0, 0, 0]) for x in (-1e9, 0.0, 0.999, 1.0, 2.5, 3.999, 4.0, 1e9)]
    assert cells == [0, 0, 0, 1, 2, 3, 3, 3]


def test_the_last_dimension_counts_fastest(cartpole):
    env = BinObservation(cartpole, (1, 1, 3, 4), [(0, 1), (0, 1), (0, 3), (0, 4)])
    assert env.cell([0, 0, 2.5, 1.5]) == 2 * 4 + 1
    assert env.bin_indices([0, 0, 2.5, 1.5]).tolist() == [0, 0, 2, 1]
    assert env.edges(3).tolist() == [0, 1, 2, 3, 4]


def test_one_bin_ignores_a_dimension(cartpole):
    env = BinObservation(cartpole, (1, 1, 6, 3), CARTPOLE_RANGES)
    rng = np.random.default_rng(1)
    for observation in rng.uniform(-2, 2, size=(200, 4)):
        moved = observation.copy()
        moved[:2] = rng.uniform(-100, 100, size=2)
        assert env.cell(observation) == env.cell(moved)


def test_the_space_bounds_are_the_default_ranges():
    env = BinObservation(gym.make("MountainCar-v0"), (6, 5))
    low, high = env.unwrapped.observation_space.low, env.unwrapped.observation_space.high
    assert env.ranges == tuple(zip(low.astype(float).tolist(), high.astype(float).tolist()))
    assert env.cell(low) == 0 and env.cell(high) == 29


def test_visits_count_every_observation_the_wrapper_returns(cartpole):
    env = BinObservation(cartpole, 3, CARTPOLE_RANGES)
    cells, _ = [env.reset(seed=0)[0]], None
    for _ in range(30):
        cell, _, terminated, truncated, _ = env.step(0)
        cells.append(cell)
        if terminated or truncated:
            cells.append(env.reset()[0])
    assert env.visits.sum() == len(cells)
    assert np.array_equal(env.visits, np.bincount(cells, minlength=81))


@pytest.mark.parametrize("bins,ranges,message", [
    ((2, 2), CARTPOLE_RANGES, "one per observation dimension"),
    (0, CARTPOLE_RANGES, r"bins\[0\] must be an integer in \[1"),
    (2.5, CARTPOLE_RANGES, "must be an integer"),
    ((100, 100, 100, 100), CARTPOLE_RANGES, "cells; at most"),
    (3, None, "no finite bounds: pass ranges"),
    (3, CARTPOLE_RANGES[:3], "must hold 4 .low, high. pairs"),
    (3, [(-1, 1), (1, 1), (-1, 1), (-1, 1)], r"ranges\[1\] must have low < high"),
    (3, [(-1, 1), (0, float("inf")), (-1, 1), (-1, 1)], r"ranges\[1\]\[1\] must be a finite number"),
])
def test_bad_bins_and_ranges_are_refused_with_what_to_change(cartpole, bins, ranges, message):
    with pytest.raises(QLearnError, match=message):
        BinObservation(cartpole, bins, ranges)


def test_only_a_flat_box_can_be_binned():
    with pytest.raises(QLearnError, match="one-dimensional Box"):
        BinObservation(gym.make("FrozenLake-v1"), 3)
    assert MAX_CELLS == 10**7


def test_make_env_refuses_continuous_worlds_and_says_how_to_bin_them():
    with pytest.raises(QLearnError, match=r"Box observations.*make_env\('CartPole-v1', bins=6\)"):
        make_env("CartPole-v1")
    with pytest.raises(QLearnError, match="Box actions.*infinitely many"):
        make_env("Pendulum-v1")
    with pytest.raises(QLearnError, match="observes Discrete.16. already"):
        make_env("FrozenLake-v1", bins=3)


def test_make_env_bins_cartpole_over_the_courses_ranges():
    env = make_env("CartPole-v1", bins=(1, 1, 6, 3))
    assert isinstance(env, BinObservation) and env.ranges == CARTPOLE_RANGES
    assert env.observation_space == spaces.Discrete(18)
    state, _ = env.reset(seed=0)
    assert state == env.cell(env.unwrapped.state)


def test_q_learning_on_binned_cartpole_is_reproducible_and_beats_random_play():
    config = Config(env_id="CartPole-v1", n_training_episodes=300, learning_rate=0.1, discount_factor=0.99,
                    max_steps=500, decay_rate=0.02, min_epsilon=0.01, seed=3)
    a = train(make_env("CartPole-v1", bins=(1, 1, 6, 3)), config, progress=False)
    b = train(make_env("CartPole-v1", bins=(1, 1, 6, 3)), config, progress=False)
    assert np.array_equal(a.Qtable, b.Qtable)
    env = make_env("CartPole-v1", bins=(1, 1, 6, 3))
    learned, _ = evaluate_agent(env, 500, 20, a.Qtable, list(range(20)))
    always_left, _ = evaluate_agent(env, 500, 20, np.zeros((18, 2)), list(range(20)))
    assert always_left < 12 and learned > 5 * always_left


def test_the_docstring_example_runs():
    import doctest

    from qlearn_helpers import binning

    result = doctest.testmod(binning)
    assert result.attempted > 0 and result.failed == 0


def test_any_sequence_of_counts_is_taken_and_a_long_one_is_refused_briefly(cartpole):
    assert BinObservation(cartpole, range(1, 5), CARTPOLE_RANGES).bins == (1, 2, 3, 4)
    assert BinObservation(cartpole, np.array([2, 2, 3, 3]), CARTPOLE_RANGES).bins == (2, 2, 3, 3)
    with pytest.raises(QLearnError) as err:
        BinObservation(cartpole, (2,) * 10_000, CARTPOLE_RANGES)
    assert "got 10,000: (2, 2, 2, 2, 2, 2, 2, 2, ...)" in str(err.value) and len(str(err.value)) < 200


def test_a_nan_observation_falls_in_no_bin(cartpole):
    env = BinObservation(cartpole, 3, CARTPOLE_RANGES)
    with pytest.raises(QLearnError, match=r"observation \[0.0, nan, 0.0, 0.0\] holds NaN"):
        env.cell([0.0, float("nan"), 0.0, 0.0])
    assert env.cell([0.0, float("inf"), 0.0, 0.0]) == env.cell([0.0, 1e9, 0.0, 0.0])  # inf: the edge bin
