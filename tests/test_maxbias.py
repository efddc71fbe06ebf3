"""MaximizationBias-v0 is Sutton & Barto's Example 6.7, and the package's tools work on it."""

import numpy as np
import pytest

from qlearn_helpers import Config, QLearnError, make_env, train, transition_table
from qlearn_helpers.course.many_runs import evaluate_many
from qlearn_helpers.course.oracle import greedy_return, value_iteration


@pytest.fixture
def world():
    env = make_env("MaximizationBias-v0")
    yield env
    env.close()


def test_right_ends_at_once_and_left_goes_through_b(world):
    assert world.observation_space.n == 3 and world.action_space.n == 10
    assert world.reset(seed=0)[0] == 0
    assert world.step(1)[:4] == (2, 0.0, True, False)
    world.reset()
    assert world.step(0)[:4] == (1, 0.0, False, False)
    state, _, terminated, truncated, _ = world.step(7)
    assert (state, terminated, truncated) == (2, True, False)


def test_b_pays_a_normal_reward_of_mean_minus_a_tenth_and_variance_one(world):
    world.reset(seed=3)
    rewards = []
    for i in range(8_000):
        world.reset()
        world.step(0)
        rewards.append(world.step(i % 10)[1])
    rewards = np.array(rewards)
    assert abs(rewards.mean() + 0.1) < 4.5 / np.sqrt(rewards.size)
    assert abs(rewards.var() - 1) < 0.08
    assert len(set(rewards.tolist())) == rewards.size  # continuous: no two alike


def test_the_table_holds_mean_rewards_and_their_spread(world):
    t = transition_table(world)
    assert t.reward[1, :, 0].tolist() == [-0.1] * 10 and np.all(t.reward_std[1] == 1.0)
    assert not t.reward_std[0].any() and t.available_actions.tolist() == [2, 10, 10]
    assert t.start.tolist() == [1.0, 0.0, 0.0] and t.terminated[1].all()


def test_value_iteration_knows_right_is_best(world):
    Q, V = value_iteration(world, 1.0)
    assert Q[0, 0] == pytest.approx(-0.1) and Q[0, 1] == 0.0 and V[0] == 0.0
    np.testing.assert_allclose(Q[1], -0.1)
    assert greedy_return(world, Q, 10) == 0.0
    left = np.zeros((3, 10))
    left[0, 0] = 1.0
    assert greedy_return(world, left, 10) == pytest.approx(-0.1)
    assert abs(evaluate_many("MaximizationBias-v0", left, 20_000, 10, seed=0).mean() + 0.1) < 0.04


def test_options_and_their_limits():
    env = make_env("MaximizationBias-v0", n_actions_b=4, mean=0.5, std=0.0)
    assert env.action_space.n == 4 and transition_table(env).reward[1, 3, 0] == 0.5
    with pytest.raises(QLearnError, match="n_actions_b"):
        make_env("MaximizationBias-v0", n_actions_b=1)
    with pytest.raises(QLearnError, match="cannot render render_mode='rgb_array'"):
        make_env("MaximizationBias-v0", render_mode="rgb_array")
    text = make_env("MaximizationBias-v0", render_mode="ansi")
    text.reset()
    assert text.render() == "[A] B end"


def test_q_learning_goes_left_too_often_double_q_learning_less(world):
    config = Config(env_id="MaximizationBias-v0", n_training_episodes=300, learning_rate=0.1,
                    discount_factor=1.0, min_epsilon=0.1, max_epsilon=0.1, decay_rate=0.0)
    lefts = {alg: np.mean([train(world, config.replace(seed=s), progress=False, algorithm=alg)
                           .episode_lengths[:100] == 2 for s in range(30)])
             for alg in ("q_learning", "double_q_learning")}
    assert lefts["q_learning"] > 0.5 > lefts["double_q_learning"] > 0.05
