"""The diagrams and figures of chapters 1-4: drawn from the numbers they are given, labelled, in
colour-blind-safe colours, and refusing what they cannot draw."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402
from matplotlib.patches import Circle, FancyArrowPatch, Rectangle  # noqa: E402

from qlearn_helpers import QLearnError, make_env  # noqa: E402
from qlearn_helpers.course import diagrams, plots  # noqa: E402

SAFE = {c.lower() for c in diagrams.OKABE_ITO.values()} | {"#ffffff", "#808080", "#000000", "#bbbbbb"}


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def texts(ax):
    return [t.get_text() for t in ax.texts]


def arrows(ax):
    return [p for p in ax.patches if isinstance(p, FancyArrowPatch)]


def test_the_loop_carries_the_step_it_is_given():
    ax = diagrams.agent_environment_loop(action="action 3 (left)", response="state 36, reward -1")
    shown = " ".join(texts(ax))
    assert "action 3 (left)" in shown and "state 36, reward -1" in shown
    assert "Agent" in shown and "Environment" in shown and len(arrows(ax)) == 2
    assert ax.get_title()


def test_the_grid_numbers_every_cell_and_hatches_the_ten_cliff_cells():
    ax = diagrams.cliff_grid()
    numbers = {int(t) for t in texts(ax) if t.isdigit()}
    assert numbers == set(range(48))
    hatched = [p for p in ax.patches if isinstance(p, Rectangle) and p.get_hatch()]
    assert len(hatched) == 10, "the cliff is hatched as well as coloured"
    faces = {to_hex(p.get_facecolor()[:3]) for p in ax.patches if isinstance(p, Rectangle)}
    assert faces <= SAFE


def test_the_best_route_is_drawn_step_by_step_with_its_running_total():
    ax = diagrams.cliff_grid(path=diagrams.BEST_ROUTE)
    assert len(arrows(ax)) == 13
    totals = [t for t in texts(ax) if t.startswith("-") and t[1:].isdigit()]
    assert totals == [str(-k) for k in range(1, 14)]


def test_a_fall_on_the_route_costs_100_and_points_back_to_the_start():
    ax = diagrams.cliff_grid(path=[36, 37, 24])
    assert [t for t in texts(ax) if t.startswith("-") and t[1:].isdigit()] == ["-100", "-101"]
    assert sum(p.get_linestyle() == "--" for p in arrows(ax)) == 1


def test_the_four_kinds_of_step_have_a_panel_each():
    fig = diagrams.step_kinds()
    titles = [ax.get_title() for ax in fig.axes]
    assert [t.split("\n")[0] for t in titles] == [kind[0] for kind in diagrams.STEP_KINDS]


def test_the_timelines_show_the_two_lengths():
    ax = diagrams.episode_timelines(ended_at=13, cut_at=99)
    assert sorted(bar.get_width() for bar in ax.patches) == [13, 99]
    assert any("terminated" in t for t in texts(ax)) and any("truncated" in t for t in texts(ax))


@pytest.mark.parametrize("epsilon", [0.0, 0.2, 1.0])
def test_the_epsilon_tree_says_each_leafs_chance(epsilon):
    ax = diagrams.epsilon_greedy_tree(epsilon=epsilon)
    shown = " ".join(texts(ax))
    assert f"= {1 - epsilon + epsilon / 4:g}" in shown and f"= {epsilon / 4:g}" in shown


def test_the_epsilon_tree_refuses_what_it_cannot_draw():
    with pytest.raises(QLearnError, match="epsilon"):
        diagrams.epsilon_greedy_tree(epsilon=1.2)
    with pytest.raises(QLearnError, match="names"):
        diagrams.epsilon_greedy_tree(n_actions=3)


def test_the_backup_diagrams_are_the_books_five():
    fig = diagrams.backup_diagrams()
    panels = {ax.get_title(): ax for ax in fig.axes}
    assert list(panels) == list(diagrams.BACKUPS)
    mc, q = panels["Monte Carlo"], panels["Q-learning"]
    assert any(isinstance(p, Rectangle) and p.get_facecolor()[:3] != (1, 1, 1) for p in mc.patches)
    assert "max" in texts(q)
    dots = {name: sum(isinstance(p, Circle) and p.get_facecolor()[:3] == (0, 0, 0) for p in ax.patches)
            for name, ax in panels.items()}
    assert dots == {"Monte Carlo": 3, "TD(0)": 1, "SARSA": 2, "Expected SARSA": 5, "Q-learning": 5}
    for name, ax in panels.items():
        assert any("target" in t for t in texts(ax)), name


# --- the figures chapters 1-4 add to plots.py ----------------------------------------------------


def test_a_row_is_read_as_the_greedy_choice_and_ties_are_named():
    _, ax = plt.subplots()
    plots.plot_row_choice(ax, [0.0, 0.0, 0.0, 0.0])
    assert "4-way tie" in ax.get_title() and "greedy: up" in ax.get_title()
    _, ax = plt.subplots()
    plots.plot_row_choice(ax, [-9.2, -108.8, -9.8, -9.8])
    colours = [to_hex(b.get_facecolor()[:3]) for b in ax.patches]
    assert colours[0] != colours[1] == colours[2]


def test_the_start_value_figure_marks_the_line_and_the_band():
    _, ax = plt.subplots()
    plots.plot_start_values(ax, [0, -10, -25], [-13, -13, -99], -20, -10.73, -1)
    labels = ax.get_legend_handles_labels()[1]
    assert any("-20" in label for label in labels) and any("-10.73" in label for label in labels)


def test_the_table_growth_counts_the_changed_cells():
    env = make_env("CliffWalking-v1")
    q = np.zeros((48, 4))
    q[36, 0] = -1
    fig = plt.figure()
    plots.plot_table_growth(fig, {"fresh": np.zeros((48, 4)), "one step": q}, env)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == ["fresh: 0 of 37 cells changed", "one step: 1 of 37 cells changed"]


def test_the_prediction_figures_draw_one_line_per_method():
    _, ax = plt.subplots()
    plots.plot_prediction_errors(ax, {"MC": np.ones((3, 10)), "TD": np.full((3, 10), 2.0)})
    assert len(ax.lines) == 2 and ax.get_xscale() == "log"
    _, ax = plt.subplots()
    plots.plot_return(ax, [-1.0] * 13, (1.0, 0.95))
    assert ax.lines[0].get_ydata()[0] == -13
    assert ax.lines[1].get_ydata()[0] == pytest.approx(-9.7332, abs=1e-4)
