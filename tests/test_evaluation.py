import imageio.v3 as iio
import numpy as np
import pytest
from gymnasium.wrappers import TimeLimit

from qlearn_helpers import QLearnError, evaluate_agent, make_env, record_frames, save_gif
from qlearn_helpers.recording import greedy_frames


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
    from qlearn_helpers.course.oracle import value_iteration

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
    wanders = np.zeros((48, 4))
    wanders[36, 0], wanders[24, 2] = 1, 1  # up from the start, down again, and so on
    frames = record_frames(make_env("CliffWalkingSlippery-v1", render_mode="rgb_array"), wanders, 7)
    assert frames.shape[0] == 8


@pytest.mark.parametrize("table, words", [
    (np.zeros((48, 4), dtype=int), "floats"),
    (np.zeros((48, 4), dtype=bool), "floats"),
    (np.where(np.eye(48, 4) > 0, np.nan, 0.0), r"finite, but Qtable\[0, 0\] is nan"),
    (np.where(np.eye(48, 4) > 0, -np.inf, 0.0), "finite"),
    (np.zeros((48, 5)), r"shape \(48, 4\)"),
    ("Q", "numpy array"),
])
def test_tables_that_would_give_a_wrong_answer_are_refused(cliff, table, words):
    with pytest.raises(QLearnError, match=words):
        evaluate_agent(cliff, 10, 1, table, None)


@pytest.mark.parametrize("seed", [5, "12", 2.5])
def test_a_single_seed_gets_a_clear_error(cliff, seed):
    with pytest.raises(QLearnError, match="seed must be a list of reset seeds, one per episode"):
        evaluate_agent(cliff, 99, 4, safe_path_table(), seed)
    assert evaluate_agent(cliff, 99, 2, safe_path_table(), (3, 4)) == (-13.0, 0.0)


def test_frames_stop_on_truncation_even_without_a_step_cap_being_hit():
    env = TimeLimit(make_env("CliffWalking-v1", render_mode="rgb_array"), max_episode_steps=3)
    frames = record_frames(env, np.zeros((48, 4)), 1_000_000)
    assert frames.shape[0] == 4


def test_frames_in_memory_are_capped():
    from qlearn_helpers.recording import MAX_FRAMES

    env = make_env("CliffWalkingSlippery-v1", render_mode="rgb_array")
    stuck = np.zeros((48, 4))
    stuck[:, 0] = 1.0  # always up: never ends, never a certain loop
    assert record_frames(env, stuck, 10_000).shape[0] == MAX_FRAMES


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


def read_gif(path):
    return iio.imread(path, index=None)


def test_the_gif_of_the_optimal_path_has_every_frame(rgb_cliff, tmp_path):
    recording = greedy_frames(rgb_cliff, safe_path_table(), 99)
    assert (len(recording.frames), recording.note) == (14, "")
    path = save_gif(recording.frames, tmp_path / "path.gif")
    back = read_gif(path)
    assert back.shape[:3] == np.stack(recording.frames).shape[:3]
    assert np.abs(back[..., :3].astype(int) - np.stack(recording.frames)).mean() < 8  # 256 colours: close


def test_the_recording_stops_where_the_path_loops(rgb_cliff):
    # all ties -> always "up": 36, 24, 12, 0, then 0 again
    recording = greedy_frames(rgb_cliff, np.zeros((48, 4)), 99)
    assert len(recording.frames) == 5
    assert "came back to state 0" in recording.note and "for ever" in recording.note


def test_the_recording_in_a_slippery_world_runs_to_its_caps():
    env = make_env("CliffWalkingSlippery-v1", render_mode="rgb_array")
    stuck = np.zeros((48, 4))
    stuck[:, 0] = 1.0  # always up: slips sideways but never ends, and never a certain loop
    recording = greedy_frames(env, stuck, 1_000, seed=0, max_frames=30)
    assert len(recording.frames) == 30
    assert recording.note == "stopped at max_frames=30 before the episode ended"
    recording = greedy_frames(env, stuck, 12, seed=0)
    assert len(recording.frames) == 13
    assert recording.note == "stopped at max_steps=12 before the episode ended"


def test_the_recording_refuses_what_it_cannot_record(cliff, rgb_cliff):
    with pytest.raises(QLearnError, match="render_mode='rgb_array'"):
        greedy_frames(cliff, safe_path_table(), 99)
    with pytest.raises(QLearnError, match="floats"):
        greedy_frames(rgb_cliff, np.zeros((48, 4), dtype=int), 99)
    with pytest.raises(QLearnError, match="max_steps"):
        greedy_frames(rgb_cliff, safe_path_table(), 10**30)
    with pytest.raises(QLearnError, match="at least one frame"):
        save_gif([], "never.gif")
