"""The pictures of chapters 10-12 (course/plots.py, "chapters 10-12"): each draws what its numbers say."""

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from qlearn_helpers import make_env
from qlearn_helpers.course.plots import (
    SAFE_COLOURS,
    draw_cartpole,
    draw_dqn,
    draw_maximization_bias_world,
    plot_binned_policy,
    plot_bins_plane,
    plot_cells_against_dimensions,
    plot_error_against_samples,
    plot_max_of_estimates,
    plot_observed_range,
    plot_scores,
    plot_traces,
    plot_values_along,
    plot_visit_histogram,
    plot_who_picks_who_values,
)
from qlearn_helpers.errors import QLearnError


def axes(n=1):
    fig = Figure(figsize=(6, 4))
    return fig.subplots(1, n) if n > 1 else fig.add_subplot()


def texts(ax):
    return " ".join(t.get_text() for t in ax.texts)


def legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_the_max_and_the_double_estimate_are_the_means_of_their_own_picks():
    first = np.array([[1.0, 0.0], [0.0, 3.0]])
    second = np.array([[5.0, 7.0], [11.0, 13.0]])
    ax = plot_max_of_estimates(axes(), first, second, -0.1)
    labels = legend_texts(ax)
    # one estimate: first[:, 0] = 1, 0; the max: 1, 3; the double estimate: second at first's argmax: 5, 13
    assert [label.rsplit("mean ", 1)[1] for label in labels[:3]] == ["+0.50", "+2.00", "+9.00"]
    assert "-0.1" in labels[3]
    with pytest.raises(QLearnError, match="first and second"):
        plot_max_of_estimates(axes(), first, second[:, :1], -0.1)


def test_the_book_world_diagram_names_its_states_and_rewards():
    ax = draw_maximization_bias_world(axes(), n_actions_b=7, mean=-0.3, std=2.0)
    shown = texts(ax)
    assert {"A", "B", "end"} <= {t.get_text() for t in ax.texts}
    assert "7 actions" in shown and "Normal(mean -0.3, sd 2)" in shown
    with pytest.raises(QLearnError, match="n_actions_b"):
        draw_maximization_bias_world(axes(), n_actions_b=1)


def test_table_a_picks_its_own_best_and_table_b_values_that_same_action():
    row_a = np.array([0.2, 1.5, 1.5, -0.3])  # a tie: the lowest action, 1, is the pick
    row_b = np.array([2.0, -0.7, 3.0, 0.1])  # B's own best (2) must not be what is shown
    left, right = axes(2)
    assert plot_who_picks_who_values((left, right), row_a, row_b) == 1
    for ax, colour in ((left, SAFE_COLOURS[1]), (right, SAFE_COLOURS[0])):
        faces = [bar.get_facecolor() for bar in ax.patches]
        assert faces[1] == to_rgba(colour) and ax.patches[1].get_hatch()
        assert all(face == to_rgba("lightgrey") for i, face in enumerate(faces) if i != 1)
    assert "+1.50" in left.get_title() and "-0.70" in right.get_title()
    with pytest.raises(QLearnError, match="axes must be 2"):
        plot_who_picks_who_values([left], row_a, row_b)
    with pytest.raises(QLearnError, match="same shape|one shape"):
        plot_who_picks_who_values((left, right), row_a, row_b[:3])


def test_values_along_draw_the_mean_of_the_runs_and_the_exact_line():
    runs = np.array([[-1.0, -4.0], [-3.0, -8.0]])
    ax = plot_values_along(axes(), [1, 2], {"learner": runs}, exact=np.array([-2.0, -5.0]))
    mean, exact = ax.lines
    np.testing.assert_allclose(mean.get_ydata(), [-2.0, -6.0])
    np.testing.assert_allclose(exact.get_ydata(), [-2.0, -5.0])
    with pytest.raises(QLearnError, match="one column per position"):
        plot_values_along(axes(), [1, 2, 3], {"learner": runs})


def test_the_bins_plane_draws_every_edge_and_numbers_every_cell_as_the_wrapper_does():
    env = make_env("CartPole-v1", bins=(1, 1, 6, 3))
    observations = np.zeros((5, 4))
    ax = plot_bins_plane(axes(), env, observations, trajectory=observations[:3])
    vertical = sorted(line.get_xdata()[0] for line in ax.lines if list(line.get_ydata()) == [0, 1])
    horizontal = sorted(line.get_ydata()[0] for line in ax.lines if list(line.get_xdata()) == [0, 1])
    assert vertical == pytest.approx(env.edges(2)[1:-1].tolist())  # axvline and axhline span the axes
    assert horizontal == pytest.approx(env.edges(3)[1:-1].tolist())
    labels = [t.get_text() for t in ax.texts]
    assert sorted(int(label.split()[1]) for label in labels) == list(range(18))
    centre = [0.0, 0.0, float(np.mean(env.edges(2)[:2])), float(np.mean(env.edges(3)[-2:]))]
    x, y = centre[2], centre[3]
    label_at = next(t.get_text() for t in ax.texts if t.get_position() == pytest.approx((x, y)))
    assert label_at == f"cell {env.cell(centre)}"
    with pytest.raises(QLearnError, match="binned world"):
        plot_bins_plane(axes(), make_env("CliffWalking-v1"), observations)
    with pytest.raises(QLearnError, match="two different dimensions"):
        plot_bins_plane(axes(), env, observations, dims=(2, 2))


def test_the_binned_policy_colours_each_cell_by_its_greedy_action_and_greys_what_was_not_learned():
    env = make_env("CartPole-v1", bins=(1, 1, 2, 2))
    Qtable = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, 0.5], [0.0, 2.0]])  # cell 2 is tied
    env.visits[:] = [3, 0, 5, 7]  # cell 1 was never seen
    ax = plot_binned_policy(axes(), env, Qtable)
    [mesh] = [c for c in ax.collections if isinstance(c, QuadMesh)]
    # rows of the mesh are the speed bins, columns the angle bins; the cell is angle bin * 2 + speed bin
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(2, 2), [[0, 2], [2, 1]])
    assert "3 visits" in texts(ax) and "0 visits" in texts(ax)
    with pytest.raises(QLearnError, match="must have 1 bin"):
        plot_binned_policy(axes(), make_env("CartPole-v1", bins=(2, 1, 2, 2)), np.zeros((8, 2)))
    with pytest.raises(QLearnError, match="Qtable must have shape"):
        plot_binned_policy(axes(), env, np.zeros((4, 3)))


def test_the_visit_histogram_puts_each_cell_in_its_band():
    ax = plot_visit_histogram(axes(), {"table": np.array([0, 5, 50, 500])})
    heights = [bar.get_height() for bar in ax.patches]
    assert heights == pytest.approx([25, 25, 25, 25, 0, 0])


def test_scores_draw_the_95_percent_interval_of_the_mean():
    ax = plot_scores(axes(), {"a": (100.0, 50.0), "b": (500.0, 0.0)}, 100, {"threshold": 475})
    [bars] = ax.containers[0].lines[2]
    segments = bars.get_segments()
    assert [s[1][0] - s[0][0] for s in segments] == pytest.approx([2 * 9.8, 0.0])
    assert any("threshold: 475" in label for label in legend_texts(ax))
    with pytest.raises(QLearnError, match="n_episodes"):
        plot_scores(axes(), {"a": (1.0, 1.0)}, 0)


def test_the_observed_range_counts_the_share_inside():
    ax = plot_observed_range(axes(), [-3.0, 0.0, 1.0, 3.0], (-2.0, 2.0), "speed")
    assert "50.0% inside" in legend_texts(ax)[0]


def test_cells_grow_as_bins_to_the_power_of_dimensions():
    ax = plot_cells_against_dimensions(axes(), bins=(3,), max_dims=5, worlds={"CartPole": 4}, cap=100)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [3, 9, 27, 81, 243])
    assert "CartPole" in texts(ax)
    with pytest.raises(QLearnError, match="max_dims"):
        plot_cells_against_dimensions(axes(), max_dims=0)


def test_the_error_plot_draws_sizes_and_a_line_falling_as_one_over_the_square_root():
    ax = plot_error_against_samples(axes(), [1, 100, 10_000], {"max": [1.5, -0.15, 0.015]},
                                    noise=[0.1, 0.01, 0.001])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [1.5, 0.15, 0.015])
    np.testing.assert_allclose(ax.lines[1].get_ydata(), [1.5, 0.15, 0.015])
    np.testing.assert_allclose(ax.lines[2].get_ydata(), [0.1, 0.01, 0.001])
    with pytest.raises(QLearnError, match="one value per sample size"):
        plot_error_against_samples(axes(), [1, 10], {"max": [1.0]})


def test_the_dqn_diagram_names_its_parts():
    shown = texts(draw_dqn(axes()))
    for part in ("replay memory", "target network", "network Q(s, a; θ)", "ε-greedy"):
        assert part in shown


def test_the_cart_and_pole_lean_the_way_the_observation_says():
    for theta in (0.15, -0.15):
        ax = draw_cartpole(axes(), [0.5, 0.1, theta, -0.3])
        pole = max(ax.lines, key=lambda line: line.get_linewidth())
        (x0, x1), (y0, y1) = pole.get_xdata(), pole.get_ydata()
        assert x0 == pytest.approx(0.5) and np.sign(x1 - x0) == np.sign(theta) and y1 > y0
        assert f"{theta:+.3f} rad" in texts(ax) and "-0.30 rad/s" in texts(ax)


def test_traces_are_drawn_step_by_step_with_their_length():
    ax = plot_traces(axes(), {"short": [0.0, 0.1, 0.2], "long": np.zeros(11)}, limit=0.2)
    assert [len(line.get_ydata()) for line in ax.lines[:2]] == [3, 11]
    assert legend_texts(ax) == ["short: 2 steps", "long: 10 steps"]
    assert sorted(line.get_ydata()[0] for line in ax.lines[2:]) == [-0.2, 0.2]
