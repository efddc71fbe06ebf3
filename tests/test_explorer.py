import io

import numpy as np
import pytest
from PIL import Image

from qlearn_helpers import QLearnError
from qlearn_helpers.algorithms import ALGORITHMS
from qlearn_helpers.course import explorer as ex
from qlearn_helpers.worlds import WORLDS

GREEDY = dict(max_epsilon=0.0, min_epsilon=0.0, decay_rate=0.0)


def settings(world="CliffWalking", algorithm="q_learning", runs=2, **changes):
    return ex.Settings(world, algorithm, runs, ex.Settings(world).config.replace(**changes))


def pixels(png):
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def smoothed_mean(returns, window):
    """The learning curve, computed independently of plots.moving_average."""
    kernel = np.ones(window) / window
    return np.mean([np.convolve(run, kernel, mode="valid") for run in returns], axis=0)


@pytest.mark.parametrize("world", list(WORLDS))
def test_every_world_trains_and_draws(world):
    s = settings(world, n_training_episodes=60, n_eval_episodes=5)
    result, summary = ex.retrain(s)
    assert result.episode_returns.shape == (2, 60) and summary["runs"] == 2
    assert summary["episodes_per_run"] == 5
    assert pixels(ex.draw(s, result)).shape == (336, 1040, 3)


def full_draw(world, s, result):
    """The picture of result drawn the plain way: every artist, one canvas.draw()."""
    picture = ex.Picture(world)
    picture.update(s, result)
    for artist in picture.figure.findobj():
        artist.set_animated(False)
    picture.canvas.draw()
    return np.asarray(picture.canvas.buffer_rgba())[..., :3]


@pytest.mark.parametrize("world", ["CliffWalking", "FrozenLake, not slippery", "Taxi"])  # Taxi: no grid
def test_updating_in_place_draws_what_a_full_draw_draws(world):
    picture = ex.Picture(world)
    changes = [dict(n_training_episodes=100),
               dict(n_training_episodes=100, learning_rate=0.9, initial_value=-5.0),  # only data moves
               dict(n_training_episodes=150),                        # new x range and title
               dict(n_training_episodes=150, discount_factor=0.6)]
    for change in changes:
        s = settings(world, **change)
        result = ex.retrain(s)[0]
        assert np.array_equal(pixels(picture.update(s, result)), full_draw(world, s, result)), change


def test_the_picture_shows_the_mean_curve_the_mean_table_and_its_greedy_arrows():
    s = settings(runs=3, n_training_episodes=200)
    result = ex.retrain(s)[0]
    picture = ex.Picture(s.world)
    picture.update(s, result)
    window = ex.smoothing(200)
    x, y = picture.line.get_data()
    assert np.allclose(y, smoothed_mean(result.episode_returns, window)) and x[0] == window
    Q = result.Qtables.mean(axis=0)
    stand = np.ones(48, bool)
    stand[37:48] = False  # the cliff and the goal: the agent never stands there
    shown = picture.image.get_array()
    assert np.array_equal(shown.mask.reshape(-1), ~stand)
    assert np.allclose(shown.compressed(), Q.max(axis=1)[stand])
    screen = {0: (0, 1), 1: (1, 0), 2: (0, -1), 3: (-1, 0)}  # CliffWalking: up, right, down, left
    greedy = np.array([screen[a] for a in Q.argmax(axis=1)])[stand]
    tied = np.isclose(Q.max(axis=1), Q.min(axis=1), rtol=1e-9, atol=1e-12)[stand]
    hidden = np.broadcast_to(picture.arrows.Umask, tied.shape)  # quiver's own record of NaN arrows
    assert np.array_equal(hidden, tied)
    u, v = picture.arrows.U, picture.arrows.V
    assert np.array_equal(u[~tied], greedy[~tied, 0]) and np.array_equal(v[~tied], -greedy[~tied, 1])


def test_a_fresh_table_gets_no_arrows_and_says_why():
    s = settings("FrozenLake, not slippery", n_training_episodes=50, **GREEDY)
    result = ex.retrain(s)[0]
    assert not result.Qtables.any()  # greedy from zeros: no reward ever seen, nothing moves
    picture = ex.Picture(s.world)
    picture.update(s, result)
    assert np.all(picture.arrows.Umask) and "no arrow" in picture.note.get_text()


def test_a_curve_below_the_worlds_range_stretches_the_panel():
    s = settings("CliffWalking, slippery", runs=3, n_training_episodes=300)  # still learning
    result = ex.retrain(s)[0]
    picture = ex.Picture(s.world)
    picture.update(s, result)
    low, high = picture.curve.get_ylim()
    tail = smoothed_mean(result.episode_returns, ex.smoothing(300))[-60:]
    assert low <= tail.min() < WORLDS[s.world].reward_range[0] and high == 0


def test_settings_start_from_the_worlds_tuned_config():
    for name, world in WORLDS.items():
        config = ex.Settings(name).config
        assert config == world.config.replace(
            n_training_episodes=min(world.config.n_training_episodes, ex.MAX_SLIDER_EPISODES))


def test_bad_settings_are_refused_with_the_allowed_values():
    with pytest.raises(QLearnError, match="world must be one of CliffWalking"):
        ex.Settings("Mars")
    with pytest.raises(QLearnError, match="runs"):
        ex.Settings(runs=0)
    with pytest.raises(QLearnError, match="algorithm"):
        ex.Settings(algorithm="monte_carlo")
    with pytest.raises(QLearnError, match="FrozenLake-v1"):
        ex.Settings("FrozenLake, slippery", config=ex.Settings().config)


def test_an_explorer_keeps_the_settings_it_was_given():
    explorer = ex.Explorer(runs=1, n_training_episodes=100, n_eval_episodes=7, decay_rate=0.0)
    explorer.controls["learning_rate"].value = 0.9
    config = explorer.settings().config
    assert (config.n_eval_episodes, config.decay_rate, config.learning_rate) == (7, 0.0, 0.9)
    assert "1 runs × 7 episodes" in explorer.status.value


def test_a_value_outside_its_control_is_refused_not_clipped():
    with pytest.raises(QLearnError, match=r"learning_rate must be in \[0.05, 1"):
        ex.Explorer(learning_rate=0.01)
    with pytest.raises(QLearnError, match="decay_rate"):
        ex.Explorer(decay_rate=0.5)
    with pytest.raises(QLearnError, match="learning_rate"):
        ex.Explorer(learning_rate=0.0)  # Config's own check comes first


def test_the_menus_offer_every_world_and_every_algorithm():
    explorer = ex.Explorer(runs=1, n_training_episodes=50)
    assert list(explorer.controls["world"].options) == list(WORLDS)
    assert list(explorer.controls["algorithm"].options) == list(ALGORITHMS)


def test_epsilon_bounds_are_put_in_order():
    explorer = ex.Explorer(runs=1, n_training_episodes=50)
    explorer.controls["min_epsilon"].value = 0.3
    explorer.controls["max_epsilon"].value = 0.1
    config = explorer.settings().config
    assert (config.min_epsilon, config.max_epsilon) == (0.1, 0.3)


def test_a_control_change_retrains_and_redraws(monkeypatch):
    calls = []
    real = ex.retrain
    monkeypatch.setattr(ex, "retrain", lambda s, **kw: calls.append(s.config.learning_rate) or real(s, **kw))
    explorer = ex.Explorer(runs=2, n_training_episodes=100)
    before = explorer.picture.value
    explorer.controls["learning_rate"].value = 0.9
    assert calls == [0.5, 0.9]
    assert explorer.picture.value != before
    assert "retrained in" in explorer.status.value and "drawn in" in explorer.status.value


@pytest.mark.parametrize("world", [w for w in WORLDS if w != "CliffWalking"])
def test_choosing_a_world_loads_its_tuned_config_and_retrains_once(monkeypatch, world):
    calls = []
    real = ex.retrain
    monkeypatch.setattr(ex, "retrain", lambda s, **kw: calls.append(s) or real(s, **kw))
    monkeypatch.setattr(ex, "MAX_SLIDER_EPISODES", 100)  # keep the retraining short
    explorer = ex.Explorer(runs=1)
    explorer.controls["world"].value = world
    assert [s.world for s in calls] == ["CliffWalking", world]
    assert calls[-1].config == ex.Settings(world).config  # every control holds the tuned value


def test_the_initial_value_control_sets_where_the_table_starts(monkeypatch):
    explorer = ex.Explorer(runs=1, n_training_episodes=50, **GREEDY)
    explorer.controls["initial_value"].value = -100.0
    result, _ = ex.retrain(explorer.settings())
    assert explorer.settings().config.initial_value == -100.0
    assert (result.Qtables[0][37:] == -100.0).all()  # cliff and goal cells are never updated


def test_unticking_decay_fixes_epsilon():
    explorer = ex.Explorer(runs=1, n_training_episodes=50)
    explorer.controls["decay"].value = False
    assert explorer.settings().config.decay_rate == 0.0


def test_the_snapshot_is_the_live_picture_as_a_plain_image():
    explorer = ex.Explorer(runs=1, n_training_episodes=50)
    assert explorer.snapshot().data == bytes(explorer.picture.value)


def evaluation(world, algorithm="q_learning", **changes):
    return ex.retrain(settings(world, algorithm, runs=5, **changes))[1]["mean"]


def test_the_things_chapter_9_asks_to_try_do_what_it_says():
    # 1. A greedy learner on the cliff: zeros are optimistic there, -100 is pessimistic.
    assert evaluation("CliffWalking", **GREEDY) == -13
    assert evaluation("CliffWalking", initial_value=-100.0, **GREEDY) < -13
    # 2. On the deterministic lake zeros are not optimistic; a start of 1 is.
    assert evaluation("FrozenLake, not slippery", **GREEDY) == 0
    assert evaluation("FrozenLake, not slippery", initial_value=1.0, **GREEDY) == 1
    # 3. Fixed epsilon 0.1 on the cliff (the floor stays at the world's 0.05, unused without decay):
    # SARSA collects more reward while learning, Q-learning has the shorter greedy path.
    fixed = dict(max_epsilon=0.1, decay_rate=0.0)
    q, q_eval = ex.retrain(settings("CliffWalking", "q_learning", runs=5, **fixed))
    sarsa, sarsa_eval = ex.retrain(settings("CliffWalking", "sarsa", runs=5, **fixed))
    assert sarsa.episode_returns[:, -100:].mean() > q.episode_returns[:, -100:].mean()
    assert q_eval["mean"] == -13 > sarsa_eval["mean"]
    # 4. gamma 1 on the deterministic lake: every value becomes 1, the start's actions tie.
    lake, lake_eval = ex.retrain(settings("FrozenLake, not slippery", runs=5, discount_factor=1.0))
    standing = [0, 1, 2, 3, 4, 6, 8, 9, 10, 13, 14]  # not a hole (5, 7, 11, 12), not the goal (15)
    assert np.allclose(lake.Qtables.mean(axis=0).max(axis=1)[standing], 1)
    assert np.allclose(lake.Qtables[:, 0], 1)  # so the tie-break picks left, into the wall
    assert evaluation("FrozenLake, not slippery") == 1 > lake_eval["mean"]
    # 5. A fast decay on the lake: no run ever reaches the goal; a slower one, some of them.
    result, _ = ex.retrain(settings("FrozenLake, not slippery", runs=5, decay_rate=0.05))
    assert not result.episode_returns.any()
    assert 0 < evaluation("FrozenLake, not slippery", decay_rate=0.01) < 1



@pytest.mark.parametrize("runs", [3, 30])  # one by one, and in lockstep
def test_a_budgeted_training_is_exactly_the_training_of_the_episodes_that_fitted(runs):
    from qlearn_helpers.course.many_runs import train_many

    config = WORLDS["Taxi"].config.replace(n_training_episodes=5_000, max_epsilon=1.0, min_epsilon=1.0,
                                           decay_rate=0.0)
    for algorithm in ("q_learning", "sarsa", "double_q_learning"):
        budgeted = train_many(config.env_id, config, runs, algorithm, seconds=0.3)
        episodes = budgeted.episode_returns.shape[1]
        assert 1 <= episodes < 5_000 and budgeted.episode_lengths.shape == (runs, episodes)
        plain = train_many(config.env_id, config.replace(n_training_episodes=episodes), runs, algorithm)
        for name in ("Qtables", "episode_returns", "episode_lengths"):
            assert np.array_equal(getattr(budgeted, name), getattr(plain, name)), (algorithm, name)


def test_within_the_budget_nothing_changes_and_the_line_says_so():
    s = settings(n_training_episodes=100)
    budgeted, _ = ex.retrain(s, seconds=60)
    plain, _ = ex.retrain(s)
    assert np.array_equal(budgeted.Qtables, plain.Qtables)
    explorer = ex.Explorer(runs=2, n_training_episodes=100)
    assert f"(budget {ex.TRAINING_SECONDS:g} s)" in explorer.status.value


def test_a_refused_value_sets_every_control_back(monkeypatch):
    explorer = ex.Explorer(runs=2, n_training_episodes=100)
    good = explorer.settings()
    explorer.holding = True  # two controls changed from code, the second one bad
    explorer.controls["learning_rate"].value = 0.9
    explorer.holding = False
    explorer.controls["discount_factor"].value = float("nan")
    assert "refused" in explorer.status.value and "discount_factor must be a finite number" in \
        explorer.status.value
    assert explorer.settings() == good
