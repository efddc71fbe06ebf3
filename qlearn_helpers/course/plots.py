"""Figures: moving averages of training, a Q-table drawn over its grid, paths and sweeps."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..errors import QLearnError, check_range
from ..transitions import grid_shape, transition_table

if TYPE_CHECKING:
    import gymnasium as gym

    from ..training import TrainingResult
    from ..transitions import Transitions

UP, RIGHT, DOWN, LEFT = (0, 1), (1, 0), (0, -1), (-1, 0)  # as (dx, dy) on screen
ARROWS = {
    "CliffWalkingEnv": (UP, RIGHT, DOWN, LEFT),
    "FrozenLakeEnv": (LEFT, DOWN, RIGHT, UP),
}
"""Screen direction of each action, per grid world: the two number their moves differently."""

PANELS = {
    "episode_reward": ("episode_returns", "Episode reward", "reward"),
    "episode_length": ("episode_lengths", "Episode length", "steps"),
    "training_error": ("training_error", "Training |TD error|", "|TD error|"),
}
"""File stem -> (TrainingResult field, title, y label) of the three training plots.

The TD error is averaged by size, |delta|: signed errors of both signs would cancel out.
"""


MAX_CURVE_POINTS = 5_000
"""Most points a moving-average curve draws (matplotlib keeps about 80 bytes a point while drawing)."""


def panel_values(result: TrainingResult, attr: str) -> np.ndarray:
    """The series a training panel averages: |TD error| for the error, the field itself otherwise."""
    values = np.asarray(getattr(result, attr), dtype=float)
    return np.abs(values) if attr == "training_error" else values


def moving_average(values: Sequence[float] | np.ndarray, window: int) -> np.ndarray:
    """Mean of each run of `window` consecutive values; the window shrinks to fit short series."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return values
    window = min(check_range("window", window, 1, np.inf, integer=True), values.size)
    cumsum = np.cumsum(np.insert(values, 0, 0.0))
    return (cumsum[window:] - cumsum[:-window]) / window


def plot_moving_average(ax: Axes, values: Sequence[float] | np.ndarray, window: int, title: str, ylabel: str,
                        xlabel: str) -> None:
    """Draw one moving-average curve on ax, with the window used in the title."""
    smooth = moving_average(values, window)
    used = min(window, max(len(values), 1))
    every = max(1, len(smooth) // MAX_CURVE_POINTS)  # a figure shows a few thousand points, not millions
    ax.plot((np.arange(len(smooth)) + used)[::every], smooth[::every])
    ax.set(title=f"{title} (moving average, window {used})", xlabel=xlabel, ylabel=ylabel)
    ax.grid(alpha=0.3)


def training_figures(result: TrainingResult, window: int = 500) -> dict[str, Figure]:
    """The article's three plots as separate figures: {file stem: Figure}."""
    figures = {}
    for stem, (attr, title, ylabel) in PANELS.items():
        fig = Figure(figsize=(6, 3.5), layout="constrained")
        xlabel = "step" if attr == "training_error" else "episode"
        plot_moving_average(fig.add_subplot(), panel_values(result, attr), window, title, ylabel, xlabel)
        figures[stem] = fig
    return figures


def plot_training(result: TrainingResult, window: int = 500) -> Figure:
    """The three moving-average panels (reward, length, TD error) side by side in one figure."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8), layout="constrained")
    for ax, (attr, title, ylabel) in zip(axes, PANELS.values()):
        xlabel = "step" if attr == "training_error" else "episode"
        plot_moving_average(ax, panel_values(result, attr), window, title, ylabel, xlabel)
    return fig


def cell_roles(transitions: Transitions) -> np.ndarray:
    """Per state: 'stand' (the agent can be there), 'goal'/'end' (episode ends on entering) or 'never'."""
    roles = np.full(transitions.n_states, "never", dtype=object)
    possible = transitions.prob > 0
    ends = possible & transitions.terminated
    if ends.any():
        roles[transitions.next_state[ends]] = "end"
        best = ends & (transitions.reward == transitions.reward[ends].max())
        roles[transitions.next_state[best]] = "goal"
    roles[transitions.next_state[possible & ~transitions.terminated]] = "stand"
    roles[transitions.start > 0] = "stand"
    return roles


NO_ARROWS = "no arrows yet: in every cell all actions are tied,\nso no action is preferred"
"""The note a Q-table plot carries when no cell has an action that stands out."""


def plot_q_table(Qtable: np.ndarray, env: gym.Env, ax: Axes | None = None,
                 title: str = "max Q per state and greedy action", arrows: bool = True) -> Axes:
    """Heatmap of max_a Q[s, a] over the grid, with each cell's greedy action as an arrow.

    Cells the agent never stands on are grey: G marks the goal, H other episode ends
    (FrozenLake's holes); CliffWalking's cliff cells are plain grey. A cell whose
    actions are all tied (a fresh table) gets no arrow: no action is preferred yet,
    and when no cell has one the plot says so.
    """
    import matplotlib.pyplot as plt

    shape = grid_shape(env)
    if shape is None:
        raise QLearnError(f"env: {env.spec.id} states are not grid cells, so there is no grid to draw; "
                          "plot_q_table draws CliffWalking and FrozenLake")
    if ax is None:
        _, ax = plt.subplots(figsize=(max(4, shape[1] * 0.75), max(2.5, shape[0] * 0.75)),
                             layout="constrained")
    Qtable = np.asarray(Qtable)
    roles = cell_roles(transition_table(env))
    arrows_of = ARROWS[type(env.unwrapped).__name__]
    values = np.ma.masked_array(Qtable.max(axis=1), mask=roles != "stand").reshape(shape)
    cmap = plt.get_cmap("viridis").with_extremes(bad="lightgrey")
    image = ax.imshow(values, cmap=cmap)
    ax.figure.colorbar(image, ax=ax, shrink=0.8, label="best value, max Q(s, a)")
    for s in np.flatnonzero(np.isin(roles, ("goal", "end"))):
        row, col = divmod(int(s), shape[1])
        ax.text(col, row, "G" if roles[s] == "goal" else "H", ha="center", va="center",
                fontsize=12, weight="bold")
    preferred = (roles == "stand") & (Qtable.max(axis=1) > Qtable.min(axis=1))
    learned = np.flatnonzero(preferred) if arrows else []
    if len(learned):
        rows, cols = np.divmod(learned, shape[1])
        dx, dy = np.array([arrows_of[a] for a in Qtable[learned].argmax(axis=1)]).T
        # One quiver for all arrows; rows grow downwards on an image, hence -dy.
        ax.quiver(cols, rows, dx, -dy, angles="xy", scale_units="xy", scale=1 / 0.7,
                  pivot="middle", color="white", width=0.006)
    elif arrows:
        ax.text(0.5, 0.5, NO_ARROWS, transform=ax.transAxes, ha="center", va="center",
                bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.9})
    ax.set(title=title, xticks=range(shape[1]), yticks=range(shape[0]), xlabel="column",
           ylabel="row")
    return ax


def plot_learning_curves(ax: Axes, curves: Mapping[str, np.ndarray], smooth: int = 10,
                         ylim: tuple[float, float] | None = None) -> Axes:
    """Mean return per episode over runs for each {label: runs x episodes}, with a 25-75 % band.

    Each run is first smoothed with a moving average of `smooth` episodes.
    """
    for label, returns in curves.items():
        smoothed = np.array([moving_average(run, smooth) for run in np.asarray(returns)])
        x = np.arange(smoothed.shape[1]) + min(smooth, np.asarray(returns).shape[1])
        line, = ax.plot(x, smoothed.mean(axis=0), label=f"{label} (mean)")
        low, high = np.percentile(smoothed, [25, 75], axis=0)
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2)
    ax.set(xlabel="episode", ylabel="sum of rewards during episode", ylim=ylim)
    ax.grid(alpha=0.3)
    ax.legend(title=f"{len(np.asarray(returns))} runs; band: 25-75 %")
    return ax


def plot_paths(ax: Axes, paths: Mapping[str, Sequence[int]], env: gym.Env) -> Axes:
    """Draw {label: list of states} over the grid, with the cells the agent never stands on in grey."""
    shape = grid_shape(env)
    roles = cell_roles(transition_table(env)).reshape(shape)
    ax.imshow(np.where(roles == "stand", 1.0, 0.6), cmap="gray", vmin=0, vmax=1)
    for i, (label, path) in enumerate(paths.items()):
        shift = (i - (len(paths) - 1) / 2) * 0.12  # keep overlapping paths apart
        rows, cols = np.divmod(np.asarray(path), shape[1])
        ax.plot(cols + shift, rows + shift, marker="o", ms=3, lw=2,
                label=f"{label} ({len(path) - 1} steps)")
    ax.set(xticks=range(shape[1]), yticks=range(shape[0]), xlabel="column", ylabel="row")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1))
    return ax


def plot_sweep(ax: Axes, table: np.ndarray, alphas: Sequence[float], epsilons: Sequence[float], title: str,
               label: str) -> Axes:
    """Heatmap of a sweep table (alphas x epsilons), each cell's value written in it."""
    table = np.asarray(table, dtype=float)
    image = ax.imshow(table, cmap="viridis")
    ax.set(xticks=range(len(epsilons)), xticklabels=epsilons, yticks=range(len(alphas)),
           yticklabels=alphas, xlabel="epsilon (fixed)", ylabel="step size alpha", title=title)
    middle = (table.min() + table.max()) / 2
    for (i, j), value in np.ndenumerate(table):
        ax.text(j, i, f"{value:.0f}", ha="center", va="center",
                color="black" if value > middle else "white")
    ax.figure.colorbar(image, ax=ax, label=label)
    return ax


# --- chapter 11: the capstone's grade, its runs and its discounts

OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000")
"""Okabe and Ito's colour-blind safe palette (blue, orange, green, purple, sky, vermilion, yellow, black)."""


def _percent(share: float) -> str:
    """A share in per cent, rounded down as the capstone's reports show it (only the best is 100.0 %)."""
    return f"{np.floor(round(1000 * share, 6)) / 10:.1f} %"


def plot_share_scale(ax: Axes, floor: float, best: float, marks: Mapping[str, float], pass_share: float,
                     title: str) -> Axes:
    """Returns on one line from the floor (a share of 0) to the best possible (1), with the pass zone shaded.

    marks: {label: an exact return}; each is drawn where it falls, with its share. A return below
    the floor (a random policy's, say) is drawn at the left edge, with its value in the label.
    """
    span = best - floor
    ax.axvspan(100 * pass_share, 100, color=OKABE_ITO[2], alpha=0.25,
               label=f"passes: {100 * pass_share:.0f} % or more")
    ax.axhline(0, color="grey", lw=1)
    for i, (label, value) in enumerate(marks.items()):
        share = 100 * (value - floor) / span
        shown = max(share, -5.0)
        ax.plot(shown, 0, "o" if share >= -5 else "<", ms=9, color=OKABE_ITO[i % len(OKABE_ITO)],
                label=f"{label}: return {value:.2f}, share {_percent(share / 100)}")
    ax.set(xlim=(-6, 104), ylim=(-1, 1), yticks=[], title=title,
           xlabel=f"share of the best possible, % (0 = floor {floor:g}, 100 = best {best:.2f})")
    ax.legend(loc="upper left", bbox_to_anchor=(0, -0.35), fontsize=9)
    return ax


def plot_run_shares(ax: Axes, groups: Mapping[str, Sequence[float]], pass_share: float, *,
                    aimed: Mapping[str, float] | None = None, title: str = "") -> Axes:
    """Each group's runs as dots (share of the best, %), its median as a bar, and the pass mark as a line.

    aimed: {group: the share of the exact optimal table for that group's discount}, drawn as a cross.
    """
    rng = np.random.default_rng(0)  # a little sideways jitter, the same every time
    for i, (label, shares) in enumerate(groups.items()):
        shares = 100 * np.asarray(shares, dtype=float)
        colour = OKABE_ITO[i % len(OKABE_ITO)]
        ax.scatter(i + rng.uniform(-0.12, 0.12, len(shares)), shares, color=colour, alpha=0.8, s=30,
                   label="one run" if i == 0 else None)
        ax.hlines(np.median(shares), i - 0.25, i + 0.25, color="black", lw=2,
                  label="median run" if i == 0 else None)
        if aimed and label in aimed:
            ax.plot(i + 0.32, 100 * aimed[label], "X", color="black", ms=9,
                    label="exact optimal table for its discount" if i == 0 else None)
    ax.axhline(100 * pass_share, color=OKABE_ITO[5], ls="--", label=f"pass mark {100 * pass_share:.0f} %")
    ax.set(xticks=range(len(groups)), xticklabels=list(groups), ylabel="share of the best possible, %",
           title=title, xlim=(-0.5, len(groups) - 0.5))
    ax.grid(alpha=0.3, axis="y")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), fontsize=9)
    return ax


def plot_discount_shares(ax: Axes, discounts: Sequence[float], shares: Sequence[float], pass_share: float,
                         title: str) -> Axes:
    """The share of the exact optimal table for each discount, against the pass mark."""
    x = np.arange(len(discounts))
    ax.plot(x, 100 * np.asarray(shares, dtype=float), "o-", color=OKABE_ITO[0],
            label="exact optimal table for the discount")
    for xi, share in zip(x, shares):
        ax.annotate(_percent(share).removesuffix(" %"), (xi, 100 * share), textcoords="offset points",
                    xytext=(0, 7), ha="center", fontsize=9)
    ax.axhline(100 * pass_share, color=OKABE_ITO[5], ls="--", label=f"pass mark {100 * pass_share:.0f} %")
    ax.set(xticks=x, xticklabels=[f"{g:g}" for g in discounts], xlabel="discount factor gamma",
           ylabel="share of the best possible, %", title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return ax


def plot_runs(ax: Axes, returns: np.ndarray, shares: Sequence[float], window: int, title: str,
              ylabel: str) -> Axes:
    """Each run's training curve (a moving average of its returns), labelled with its graded share."""
    for i, (run, share) in enumerate(zip(np.asarray(returns), shares)):
        smooth = moving_average(run, window)
        used = min(window, max(len(run), 1))
        every = max(1, len(smooth) // MAX_CURVE_POINTS)
        ax.plot((np.arange(len(smooth)) + used)[::every], smooth[::every],
                color=OKABE_ITO[i % len(OKABE_ITO)], label=f"run {i + 1}: graded {_percent(share)}")
    ax.set(title=f"{title} (moving average, window {window})", xlabel="episode", ylabel=ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    return ax


def plot_steps_left(ax: Axes, curves: Mapping[str, Sequence[float]], title: str, ylabel: str) -> Axes:
    """Curves over the steps an episode may take, 1, 2, ...: e.g. the best return, and a table's."""
    for i, (label, values) in enumerate(curves.items()):
        ax.plot(np.arange(1, len(values) + 1), values, color=OKABE_ITO[i % len(OKABE_ITO)], label=label)
    ax.set(xlabel="steps the episode may take", ylabel=ylabel, title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return ax


def plot_check_flow(ax: Axes, runs: Sequence[float], pass_share: float) -> Axes:
    """A diagram of check_capstone: your choices, five runs in a fresh process, their shares, the median."""
    from matplotlib.patches import FancyBboxPatch

    median = float(np.median(runs))
    boxes = [("your function\nreturns\n(algorithm, Config)", OKABE_ITO[4]),
             (f"a fresh Python\ntrains the recipe\n{len(runs)} times", OKABE_ITO[1]),
             ("each run graded\nexactly:\n" + "\n".join(_percent(s) for s in runs), OKABE_ITO[2]),
             (f"median run\n{_percent(median)}\n" + ("passes" if median >= pass_share else "fails")
              + f" (mark {100 * pass_share:.0f} %)", OKABE_ITO[3])]
    width, gap = 2.2, 0.7
    for i, (text, colour) in enumerate(boxes):
        x = i * (width + gap)
        ax.add_patch(FancyBboxPatch((x, 0), width, 3, boxstyle="round,pad=0.1", facecolor=colour,
                                    alpha=0.35, edgecolor="black"))
        ax.text(x + width / 2, 1.5, text, ha="center", va="center", fontsize=10)
        if i:
            ax.annotate("", xy=(x - 0.05, 1.5), xytext=(x - gap + 0.05, 1.5),
                        arrowprops={"arrowstyle": "->", "lw": 1.5})
    ax.set(xlim=(-0.3, len(boxes) * (width + gap) - gap + 0.3), ylim=(-0.3, 3.3),
           title="How check_capstone grades a recipe")
    ax.axis("off")
    return ax
