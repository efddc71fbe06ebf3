"""The pictures of chapters 5-9: each draws the numbers it is given, in the place they belong."""

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.collections import PolyCollection

from qlearn_helpers import Config, make_env, train, transition_table
from qlearn_helpers.course.plots import (
    ARROWS,
    cell_roles,
    plot_learned_and_earned,
    plot_q_triangles,
    plot_run_means,
    plot_schedule_and_returns,
    plot_slips,
    plot_start_sweep,
    plot_state_values,
    plot_table_filling,
    plot_td_error_histograms,
    plot_td_update,
    plot_three_targets,
    plot_worlds,
    snapshot_tables,
    three_targets,
)
from qlearn_helpers.errors import QLearnError


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def triangles(ax):
    [polys] = [c for c in ax.collections if isinstance(c, PolyCollection)]
    return polys


def test_snapshots_are_the_tables_of_train_after_that_many_episodes(cliff):
    config = Config(n_training_episodes=12)
    result, tables = snapshot_tables(cliff, config, [0, 3, 12])
    alone = train(cliff, config, progress=False)
    np.testing.assert_array_equal(result.Qtable, alone.Qtable)  # watching does not change the run
    np.testing.assert_array_equal(result.episode_returns, alone.episode_returns)
    assert list(tables) == [0, 3, 12]
    assert not tables[0].any()
    np.testing.assert_array_equal(tables[3], train(cliff, config.replace(n_training_episodes=3),
                                                   progress=False).Qtable)
    np.testing.assert_array_equal(tables[12], alone.Qtable)
    assert tables[3] is not tables[12] and not np.array_equal(tables[3], tables[12])


def test_snapshots_refuse_two_tables_and_counts_outside_the_run(cliff):
    with pytest.raises(QLearnError, match="learns two"):
        snapshot_tables(cliff, Config(n_training_episodes=5), [1], algorithm="double_q_learning")
    with pytest.raises(QLearnError, match=r"at\[\]"):
        snapshot_tables(cliff, Config(n_training_episodes=5), [6])


@pytest.mark.parametrize("env_id,kwargs", [("CliffWalking-v1", {}),
                                           ("FrozenLake-v1", {"is_slippery": False})])
def test_each_value_is_a_triangle_pointing_where_its_action_moves(env_id, kwargs):
    env = make_env(env_id, **kwargs)
    model = transition_table(env)
    q = np.random.default_rng(0).normal(size=(env.observation_space.n, 4))
    _, ax = plt.subplots()
    polys = plot_q_triangles(ax, q, env)
    assert polys is triangles(ax)
    stand = np.flatnonzero(cell_roles(model) == "stand")
    np.testing.assert_array_equal(polys.get_array(), q[stand].ravel())
    cols = env.unwrapped.desc.shape[1] if hasattr(env.unwrapped, "desc") else 12
    for k, (s, a) in enumerate((s, a) for s in stand for a in range(4)):
        centroid = polys.get_paths()[k].vertices[:3].mean(axis=0)
        row, col = divmod(int(s), cols)
        dx, dy = ARROWS[type(env.unwrapped).__name__][a]
        assert np.sign(centroid[0] - col) == dx and np.sign(row - centroid[1]) == dy


def test_framed_cells_are_the_cells_given():
    _, ax = plt.subplots()
    plot_q_triangles(ax, np.zeros((48, 4)), make_env(), outline=[13, 36])
    framed = [p for p in ax.patches if not p.get_fill()]
    assert sorted((p.get_x(), p.get_y()) for p in framed) == [(-0.5, 2.5), (0.5, 0.5)]


def test_the_update_picture_shows_the_rules_own_numbers():
    q = np.zeros((48, 4))
    q[36, 0], q[24] = -2.0, [-1.0, -2.0, -0.5, -3.0]
    fig = plot_td_update(q, make_env(), 36, 0, -1.0, 24, 0.7, 0.95)
    line = fig.axes[1]
    marks = [m.get_xdata()[0] for m in line.lines if m.get_marker() not in ("None", None, "")]
    target = -1.0 + 0.95 * -0.5
    np.testing.assert_allclose(marks, [-2.0, target, -2.0 + 0.7 * (target + 2.0)])
    assert q[36, 0] == -2.0, "the table passed in is not changed"
    assert "-1.475" in line.get_title()


def test_small_multiples_frame_exactly_the_rows_that_changed(cliff):
    result, tables = snapshot_tables(cliff, Config(n_training_episodes=3), [0, 1, 2, 3])
    fig = plot_table_filling(tables, cliff, [1, 3], ncols=2)
    for ax, n in zip(fig.axes, (1, 3)):
        changed = int((tables[n] != tables[n - 1]).any(axis=1).sum())
        assert changed > 0 and f"{changed} cells changed" in ax.get_title()
        assert len([p for p in ax.patches if not p.get_fill()]) == changed
    with pytest.raises(QLearnError, match="missing for"):
        plot_table_filling({3: tables[3]}, cliff, [3])


def test_the_schedule_panel_draws_each_episodes_epsilon(cliff):
    result = train(cliff, Config(n_training_episodes=30), progress=False)
    fig = plot_schedule_and_returns(result, window=10)
    np.testing.assert_array_equal(fig.axes[0].lines[0].get_ydata(), result.epsilons)
    np.testing.assert_array_equal(fig.axes[1].lines[0].get_ydata(), result.episode_returns)
    np.testing.assert_array_equal(fig.axes[2].lines[0].get_ydata(), result.episode_lengths)
    assert [a.get_xlabel() for a in fig.axes] == ["episode"] * 3


def test_learned_and_earned_draws_both_series_and_the_best(cliff):
    result = train(cliff, Config(n_training_episodes=20), progress=False)
    _, ax = plt.subplots()
    plot_learned_and_earned(ax, result, [0, 10, 20], [-99.0, -99.0, -13.0], window=5, best=-13)
    earned, learned, best = ax.lines
    np.testing.assert_allclose(earned.get_ydata()[0], result.episode_returns[:5].mean())
    assert list(learned.get_ydata()) == [-99.0, -99.0, -13.0] and list(best.get_ydata()) == [-13, -13]


def test_histograms_count_every_error_and_keep_the_sign():
    errors = {"a": np.array([-5.0, -5.0, 0.0, 3.0]), "b": np.array([1.0, 2.0])}
    _, ax = plt.subplots()
    plot_td_error_histograms(ax, errors, bins=8)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == ["a: mean -1.750, mean size 3.250", "b: mean 1.500, mean size 1.500"]
    highest = [patch.get_path().vertices[:, 1].max() for patch in ax.patches]
    assert highest == [2, 1]  # a: the two -5s share a bin; b: one error a bin
    assert ax.get_yscale() == "log"


def test_three_targets_match_the_formulas_by_hand():
    rng = np.random.default_rng(1)
    q = rng.normal(size=(48, 4))
    targets = three_targets(q, 25, 1, -1.0, 26, 2, 0.1, 0.9)
    row = q[26]
    assert targets["q_learning"] == pytest.approx(-1 + 0.9 * row.max())
    assert targets["sarsa"] == pytest.approx(-1 + 0.9 * row[2])
    assert targets["expected_sarsa"] == pytest.approx(-1 + 0.9 * (0.1 / 4 * row.sum() + 0.9 * row.max()))
    np.testing.assert_array_equal(q, np.random.default_rng(1).normal(size=(48, 4)))  # q untouched
    fig = plot_three_targets(q, make_env(), 25, 1, -1.0, 26, 2, 0.1, 0.9)
    widths = sorted(p.get_width() for p in fig.axes[1].patches)
    np.testing.assert_allclose(widths, sorted(targets.values()))


def test_state_values_are_written_in_their_cells_and_the_path_drawn():
    env = make_env()
    V = -np.arange(48, dtype=float)
    _, ax = plt.subplots()
    plot_state_values(ax, V, env, path=[36, 24, 25])
    stand = np.flatnonzero(cell_roles(transition_table(env)) == "stand")
    written = [t.get_text() for t in ax.texts if t.get_text() != "G"]
    assert written == [f"{V[s]:.1f}" for s in stand]
    [path] = ax.lines
    np.testing.assert_array_equal(path.get_xdata(), [0, 0, 1])


def test_worlds_are_drawn_side_by_side_and_need_pictures():
    fig = plot_worlds({"cliff": make_env(render_mode="rgb_array"),
                       "lake": make_env("FrozenLake-v1", render_mode="rgb_array")})
    assert [a.get_title() for a in fig.axes] == ["cliff", "lake"] and all(a.images for a in fig.axes)
    with pytest.raises(QLearnError, match="rgb_array"):
        plot_worlds({"cliff": make_env()})


def test_slips_read_the_model_and_only_up_is_safe_above_the_cliff():
    fig = plot_slips(make_env("CliffWalkingSlippery-v1"), 25)
    titles = [a.get_title() for a in fig.axes]
    assert titles == ["up: falls with probability 0", "right: falls with probability 0.33",
                      "down: falls with probability 0.33", "left: falls with probability 0.33"]
    with pytest.raises(QLearnError, match="slippery grid"):
        plot_slips(make_env(), 25)  # on the plain cliff a move has one outcome


def test_run_means_draw_each_run_the_interval_and_the_references():
    _, ax = plt.subplots()
    plot_run_means(ax, [0.1, 0.5, 0.9], (0.2, 0.8), {"optimum": 0.74, "threshold": None}, "lake")
    dots = ax.lines[0]
    assert list(dots.get_ydata()) == [0.1, 0.5, 0.9]
    bar = ax.collections[0].get_segments()[0]
    np.testing.assert_allclose(bar[:, 1], [0.2, 0.8])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "optimum: 0.74" in labels and not any("threshold" in t for t in labels)


def test_start_sweep_marks_its_dividing_line():
    _, ax = plt.subplots()
    plot_start_sweep(ax, [0, -10, -30], [-13, -15, -99], line=-20, line_label="r / (1 - gamma)")
    assert list(ax.lines[0].get_ydata()) == [-13, -15, -99]
    assert ax.lines[1].get_xdata()[0] == -20
