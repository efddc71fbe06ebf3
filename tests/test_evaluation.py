import imageio.v3 as iio
import numpy as np
import pytest
from gymnasium.wrappers import TimeLimit

from qlearn_helpers import QLearnError, evaluate_agent, make_env, record_frames, save_gif


def safe_path_table():
    """A hand-made table whose greedy policy walks the 13-step path: up, 11 x right, down."""
    q = np.zeros((48, 4))
    q[36, 0] = 1.0
    q[24:35, 1] = 1.0
    q[35, 2] = 1.0
    return q


def test_hand_made_optimal_policy_scores_minus_13(cliff):
    assert evaluate_agent(cliff, 99, 5, safe_path_table(), None) == (-13.0, 0.0)


def test_policy_along_the_cliff_edge_falls_every_time(cliff):
    q = np.zeros((48, 4))
    q[36, 1] = 1.0  # right from the start is the cliff: back to start, forever
    mean, std = evaluate_agent(cliff, 20, 3, q, [1, 2, 3])
    assert (mean, std) == (-100.0 * 20, 0.0)


def test_stochastic_env_gives_a_spread_and_seeds_make_it_repeatable():
    from qlearn_helpers.oracle import value_iteration

    env = make_env("FrozenLake-v1")
    q, _ = value_iteration(env, 0.99)
    seeds = list(range(50))
    first = evaluate_agent(env, 100, 50, q, seeds)
    assert 0 < first[0] < 1 and first[1] > 0  # some episodes reach the goal, some fall in
    assert first == evaluate_agent(env, 100, 50, q, seeds)
    assert first != evaluate_agent(env, 100, 50, q, list(range(50, 100)))


def test_short_seed_list_is_refused(cliff):
    with pytest.raises(QLearnError, match="n_eval_episodes=4"):
        evaluate_agent(cliff, 99, 4, safe_path_table(), [0, 1])


def test_bad_counts_and_shapes_are_refused(cliff):
    with pytest.raises(QLearnError, match="max_steps"):
        evaluate_agent(cliff, 0, 4, safe_path_table(), None)
    with pytest.raises(QLearnError, match="n_eval_episodes"):
        evaluate_agent(cliff, 10, 0, safe_path_table(), None)
    with pytest.raises(QLearnError, match="shape"):
        evaluate_agent(cliff, 10, 1, np.zeros((48, 3)), None)


@pytest.fixture
def rgb_cliff():
    env = make_env("CliffWalking-v1", render_mode="rgb_array")
    yield env
    env.close()


def test_frames_of_the_optimal_path(rgb_cliff):
    frames = record_frames(rgb_cliff, safe_path_table(), 99)
    assert frames.shape[0] == 14 and frames.shape[-1] == 3  # start + 13 moves
    assert not np.array_equal(frames[0], frames[-1])


def test_frames_stop_at_max_steps_when_the_policy_never_arrives(rgb_cliff):
    frames = record_frames(rgb_cliff, np.zeros((48, 4)), 7)  # all ties -> always "up"
    assert frames.shape[0] == 8


def test_frames_stop_on_truncation_even_without_a_step_cap_being_hit():
    env = TimeLimit(make_env("CliffWalking-v1", render_mode="rgb_array"), max_episode_steps=3)
    frames = record_frames(env, np.zeros((48, 4)), 1_000_000)
    assert frames.shape[0] == 4


def test_frames_need_an_rgb_env(cliff):
    with pytest.raises(QLearnError, match="render_mode='rgb_array'"):
        record_frames(cliff, safe_path_table(), 10)


def test_gif_round_trip(rgb_cliff, tmp_path):
    frames = record_frames(rgb_cliff, safe_path_table(), 99)
    path = save_gif(frames, tmp_path / "path.gif", fps=4)
    back = iio.imread(path, index=None)
    assert back.shape[:3] == frames.shape[:3]
    with pytest.raises(QLearnError, match="fps"):
        save_gif(frames, tmp_path / "x.gif", fps=0)
