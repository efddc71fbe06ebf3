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
    from matplotlib.collections import PolyCollection
    from matplotlib.colors import Normalize
    from matplotlib.image import AxesImage

    from ..config import Config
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


OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000")
"""Okabe and Ito's colours (blue, orange, green, purple, sky blue, vermilion, yellow, black): told
apart by every eye, colour-blind ones included."""
SAFE_COLOURS = tuple(c for c in OKABE_ITO if c != "#F0E442")
"""The same for lines and marks on white, where yellow is too pale."""


# --- chapters 1-4

ACTION_NAMES = ("up", "right", "down", "left")
"""CliffWalking's actions, in their numbers' order."""


def plot_row_choice(ax: Axes, row: Sequence[float], names: Sequence[str] = ACTION_NAMES,
                    title: str = "one row of the table") -> Axes:
    """One state's row as bars, the greedy choice (np.argmax: the lowest of tied bests) marked."""
    row = np.asarray(row, dtype=float)
    best = int(np.argmax(row))
    colors = ["#0072B2" if a == best else "#BBBBBB" for a in range(len(row))]
    bars = ax.bar(range(len(row)), row, color=colors, edgecolor="black")
    ties = int(np.isclose(row, row[best]).sum())
    for bar, value in zip(bars, row):
        ax.annotate(f"{value:.2f}", (bar.get_x() + bar.get_width() / 2, value), ha="center",
                    va="bottom" if value >= 0 else "top", fontsize=9,
                    xytext=(0, 3 if value >= 0 else -3), textcoords="offset points")
    note = f"{ties}-way tie: np.argmax takes the first" if ties > 1 else "the largest value wins"
    ax.set(xticks=range(len(row)), xticklabels=[f"{a} {n}" for a, n in enumerate(names)],
           ylabel="Q(s, a)", xlabel="action", title=f"{title}\ngreedy: {names[best]} ({note})")
    ax.axhline(0, color="black", lw=0.8)
    if np.ptp(row) == 0 and row[0] == 0:
        ax.set_ylim(-1, 1)  # a fresh row: show the zeros on a readable scale
    else:
        ax.margins(y=0.25)
    return ax


def plot_q_matrix(ax: Axes, Qtable: np.ndarray, names: Sequence[str] = ACTION_NAMES,
                  title: str = "the Q-table as it is stored", vmin: float | None = None) -> Axes:
    """The table itself as a heat map: one column per state, one row per action (transposed to fit)."""
    image = ax.imshow(np.asarray(Qtable, dtype=float).T, aspect="auto", cmap="viridis", vmin=vmin,
                      vmax=0 if vmin is not None else None, interpolation="nearest")
    ax.figure.colorbar(image, ax=ax, label="Q(s, a)")
    ax.set(yticks=range(len(names)), yticklabels=names, xlabel="state (row of the table)",
           ylabel="action (column)", title=title)
    return ax


def plot_table_growth(fig: Figure, snapshots: Mapping[str, np.ndarray], env: gym.Env) -> Figure:
    """Small multiples of max_a Q over the grid, one per snapshot, on one shared colour scale."""
    import matplotlib.pyplot as plt

    shape = grid_shape(env)
    roles = cell_roles(transition_table(env))
    tables = [np.asarray(t, dtype=float) for t in snapshots.values()]
    low = min(float(t.max(axis=1)[roles == "stand"].min()) for t in tables)
    cmap = plt.get_cmap("viridis").with_extremes(bad="lightgrey")
    axes = fig.subplots(int(np.ceil(len(tables) / 2)), 2, squeeze=False)
    for ax, (label, table) in zip(axes.flat, snapshots.items()):
        best = np.ma.masked_array(np.asarray(table).max(axis=1), mask=roles != "stand")
        image = ax.imshow(best.reshape(shape), cmap=cmap, vmin=low, vmax=0)
        changed = int(((np.asarray(table) != 0).any(axis=1) & (roles == "stand")).sum())
        ax.set(title=f"{label}: {changed} of 37 cells changed", xticks=[], yticks=[])
    for ax in axes.flat[len(tables):]:
        ax.axis("off")
    fig.colorbar(image, ax=axes, shrink=0.8, label="best value, max Q(s, a)")
    return fig


def plot_start_values(ax: Axes, starts: Sequence[float], scores: Sequence[float], boundary: float,
                      true_low: float, true_high: float) -> Axes:
    """Greedy evaluation against the table's starting value, with the boundary and the true values' band."""
    ax.axvspan(true_low, true_high, color="#009E73", alpha=0.2,
               label=f"true values of the moves that do not fall [{true_low:.2f}, {true_high:.0f}]")
    ax.axvline(boundary, color="#D55E00", ls="--", lw=2, label=f"r / (1 - γ) = {boundary:g}")
    ax.plot(starts, scores, "o-", color="#0072B2", label="greedy learner's evaluation")
    ax.set(xlabel="starting value q0 of every cell", ylabel="greedy evaluation (reward)",
           title="Where a greedy learner (epsilon 0) stops exploring by itself")
    ax.invert_xaxis()
    ax.legend(loc="center left", fontsize=9)
    ax.grid(alpha=0.3)
    return ax


def plot_epsilon_run(fig: Figure, epsilons: np.ndarray, returns: np.ndarray, lengths: np.ndarray,
                     window: int = 50) -> Figure:
    """Epsilon, the share of episodes with a fall and the episode length, on one shared episode axis."""
    axes = fig.subplots(3, 1, sharex=True)
    episodes = np.arange(len(epsilons))
    axes[0].plot(episodes, epsilons, color="#0072B2")
    axes[0].set(ylabel="epsilon", ylim=(0, 1.05), title="What the agent does while epsilon decays")
    fell = (np.asarray(returns) <= -100).astype(float)  # without a fall an episode pays at most -99
    for ax, values, label in ((axes[1], fell, "share with a fall"), (axes[2], lengths, "steps")):
        smooth = moving_average(values, window)
        ax.plot(episodes[len(episodes) - len(smooth):], smooth, color="#D55E00")
        ax.set(ylabel=label)
        ax.grid(alpha=0.3)
    axes[1].set_title(f"moving averages over {window} episodes", fontsize=9, loc="right")
    axes[2].set(xlabel="episode")
    axes[0].grid(alpha=0.3)
    return fig


def plot_return(ax: Axes, rewards: Sequence[float], discounts: Sequence[float]) -> Axes:
    """G_t, the return still to come after each step t of one episode, for each discount."""
    rewards = np.asarray(rewards, dtype=float)
    for gamma, style in zip(discounts, ("o-", "s--", "^:")):
        G, returns = 0.0, []
        for r in rewards[::-1]:
            G = r + gamma * G
            returns.append(G)
        ax.plot(range(len(rewards)), returns[::-1], style, label=f"γ = {gamma:g}: G_0 = {returns[-1]:.2f}")
    ax.set(xlabel="step t of the episode", ylabel="return G_t still to come",
           title="The return of the 13-step path, counted from each step")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_values(ax: Axes, V: np.ndarray, env: gym.Env, policy: np.ndarray | None = None,
                title: str = "V(s) on the grid", digits: int = 1) -> Axes:
    """State values over the grid, each written in its cell; policy's likeliest action as an arrow."""
    import matplotlib.pyplot as plt

    shape = grid_shape(env)
    roles = cell_roles(transition_table(env))
    values = np.ma.masked_array(np.asarray(V, dtype=float), mask=roles != "stand")
    cmap = plt.get_cmap("viridis").with_extremes(bad="lightgrey")
    image = ax.imshow(values.reshape(shape), cmap=cmap)
    ax.figure.colorbar(image, ax=ax, shrink=0.8, label="V(s)")
    arrows_of = ARROWS[type(env.unwrapped).__name__]
    for s in np.flatnonzero(roles == "stand"):
        row, col = divmod(int(s), shape[1])
        ax.text(col, row + 0.28, f"{V[s]:.{digits}f}", ha="center", va="center", fontsize=7.5,
                color="white" if values[s] < (values.min() + values.max()) / 2 else "black")
        if policy is not None:
            dx, dy = arrows_of[int(np.argmax(policy[s]))]
            ax.annotate("", (col + 0.3 * dx, row - 0.1 - 0.3 * dy), (col - 0.3 * dx, row - 0.1 + 0.3 * dy),
                        arrowprops={"arrowstyle": "->", "color": "white", "lw": 1.2})
    ax.set(title=title, xticks=range(shape[1]), yticks=range(shape[0]), xlabel="column", ylabel="row")
    return ax


def plot_prediction_errors(ax: Axes, curves: Mapping[str, np.ndarray]) -> Axes:
    """Mean RMS error over seeds against episodes for each {label: seeds x episodes}, with a 10-90 % band."""
    for (label, errors), color in zip(curves.items(), ("#0072B2", "#D55E00", "#009E73", "#CC79A7")):
        errors = np.asarray(errors, dtype=float)
        x = np.arange(1, errors.shape[1] + 1)
        ax.plot(x, errors.mean(axis=0), color=color, label=f"{label} (mean)")
        low, high = np.percentile(errors, [10, 90], axis=0)
        ax.fill_between(x, low, high, color=color, alpha=0.2)
    ax.set(xscale="log", xlabel="episodes seen", ylabel="RMS error against the exact V^π",
           title="Learning the walker's values from episodes")
    ax.legend(title=f"{len(errors)} seeds; band: 10-90 %")
    ax.grid(alpha=0.3, which="both")
    return ax


def plot_running_totals(ax: Axes, episodes: Mapping[str, Sequence[float]]) -> Axes:
    """The sum of rewards so far against the step, for each {label: rewards of one episode}."""
    for (label, rewards), color in zip(episodes.items(), ("#0072B2", "#D55E00", "#009E73")):
        totals = np.cumsum(rewards)
        ax.step(np.arange(1, len(totals) + 1), totals, where="post", color=color,
                label=f"{label}: {len(totals)} steps, return {totals[-1]:g}")
    ax.set(xlabel="step", ylabel="sum of rewards so far", title="The return builds up step by step")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_learned_vs_exact(ax: Axes, learned: np.ndarray, exact: np.ndarray, states: Sequence[int]) -> Axes:
    """Each state's learned best value against its exact one, with the line where they would agree."""
    states = np.asarray(states, dtype=int)
    x, y = np.asarray(exact, dtype=float)[states], np.asarray(learned, dtype=float)[states]
    ax.scatter(x, y, color="#0072B2", label=f"{len(states)} cells the agent can stand on")
    low, high = min(x.min(), y.min()), max(x.max(), y.max())
    ax.plot([low, high], [low, high], "--", color="grey", label="learned = exact")
    ax.set(xlabel="exact best value, V*(s) = max Q*(s, a)", ylabel="learned best value, max Q(s, a)",
           title="Learned against exact: above the line is too high")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_action_shares(ax: Axes, shares: Mapping[float, Sequence[float]], greedy: int = 0,
                       names: Sequence[str] = ACTION_NAMES) -> Axes:
    """Counted share of each action for each {epsilon: shares}, with the expected share as a black tick."""
    width = 0.8 / len(shares)
    colors = ("#0072B2", "#E69F00", "#009E73", "#CC79A7")
    for i, ((epsilon, share), color) in enumerate(zip(shares.items(), colors)):
        x = np.arange(len(share)) + (i - (len(shares) - 1) / 2) * width
        ax.bar(x, share, width, color=color, label=f"ε = {epsilon:g}")
        n = len(share)
        expected = [1 - epsilon + epsilon / n if a == greedy else epsilon / n for a in range(n)]
        ax.hlines(expected, x - width / 2, x + width / 2, color="black", lw=2,
                  label="expected" if i == 0 else None)
    ax.set(xticks=range(len(names)), xticklabels=[f"{a} {n}" for a, n in enumerate(names)], ylim=(0, 1.05),
           xlabel=f"action ({names[greedy]} is the greedy one)", ylabel="share of 10,000 choices",
           title="Counted against expected: 1 - ε + ε/4 for the greedy action, ε/4 for each other")
    ax.legend()
    return ax


def plot_sweeps(ax: Axes, sweeps: np.ndarray, states: Mapping[str, int], exact: np.ndarray) -> Axes:
    """V_k(s) against the sweep k for each {label: state}, with each state's exact value dashed."""
    for (label, state), color in zip(states.items(), ("#0072B2", "#D55E00", "#009E73", "#CC79A7")):
        ax.plot(np.arange(len(sweeps)), sweeps[:, state], color=color, label=f"{label}: V_k({state})")
        ax.axhline(exact[state], color=color, ls="--", lw=1)
    ax.set(xlabel="sweep k", ylabel="V_k(s)", title="Policy evaluation: each sweep backs the values "
           "up one more step (dashed: the limit)")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_estimates(ax: Axes, estimates: Mapping[str, np.ndarray], truth: float, state: int) -> Axes:
    """One state's estimate after each episode for each {label: values}, against its true value."""
    for (label, values), color in zip(estimates.items(), ("#0072B2", "#D55E00", "#009E73")):
        ax.plot(np.arange(1, len(values) + 1), values, color=color, label=label)
    ax.axhline(truth, color="black", ls="--", label=f"true value {truth:g}")
    ax.set(xlabel="episodes seen", ylabel=f"estimate of V({state})", xscale="log",
           title=f"Estimates of V({state}) episode by episode")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    return ax


def plot_returns_histogram(ax: Axes, returns: Sequence[float], bins: int = 40) -> Axes:
    """A histogram of episode returns, with their mean as a dashed line."""
    returns = np.asarray(returns, dtype=float)
    ax.hist(returns, bins=bins, color="#56B4E9", edgecolor="black")
    ax.axvline(returns.mean(), color="#D55E00", ls="--", lw=2, label=f"mean {returns.mean():.1f}")
    ax.set(xlabel="return of one episode", ylabel="episodes", yscale="log",
           title=f"Returns of {len(returns):,} episodes from the start")
    ax.legend()
    return ax


def plot_along(ax: Axes, values: Mapping[str, np.ndarray], cells: Sequence[int], title: str) -> Axes:
    """Values of the cells of a route, in the route's order, for each {label: V}."""
    cells = list(cells)
    styles = ("k--", "o-", "s-", "^-")
    for (label, V), style in zip(values.items(), styles):
        ax.plot(range(len(cells)), np.asarray(V)[cells], style, label=label)
    ax.set(xticks=range(len(cells)), xticklabels=cells, xlabel="cell of the route, from the start",
           ylabel="V(s)", title=title)
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


def plot_convergence(ax: Axes, episodes: Sequence[int], values: Sequence[float], exact: float,
                     what: str) -> Axes:
    """One learned value against the number of training episodes, with its exact value dashed."""
    ax.plot(episodes, values, "o-", color="#0072B2", label=f"learned {what}")
    ax.axhline(exact, color="#D55E00", ls="--", label=f"exact {exact:.2f}")
    ax.set(xscale="log", xlabel="training episodes", ylabel=what,
           title=f"{what} comes down from 0 towards its exact value")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    return ax


def plot_episode_lengths(ax: Axes, lengths: Mapping[str, Sequence[int]]) -> Axes:
    """The length of each training episode, one line per {label: lengths}."""
    for (label, steps), style in zip(lengths.items(), ("o-", "s--", "^:")):
        ax.plot(np.arange(1, len(steps) + 1), steps, style, ms=3, label=label)
    ax.set(xlabel="training episode", ylabel="steps (99: cut by the cap)",
           title="Episode lengths of greedy learners")
    ax.legend()
    ax.grid(alpha=0.3)
    return ax


# --- chapters 5-9: one update on the grid, a table filling in, what was learned against what was
# earned, the three targets, the worlds side by side

"""Okabe and Ito's colour-blind-safe palette: blue, orange, green, purple, sky blue, vermillion, yellow,
black."""


def snapshot_tables(env: gym.Env, config: Config, at: Sequence[int],
                    algorithm: str = "q_learning") -> tuple[TrainingResult, dict[int, np.ndarray]]:
    """train(env, config), and {n: a copy of the table after n finished episodes} for each n in `at`.

    The copies are taken as an episode begins (a wrapper around env sees each reset), so the
    run is exactly train()'s own.
    """
    import gymnasium

    from ..algorithms import check_algorithm
    from ..tabular import initialize_q_table
    from ..training import train

    class Snapshots(gymnasium.Wrapper):
        def reset(self, **kwargs):
            if finished[0] in at:
                tables[finished[0]] = Qtable.copy()
            finished[0] += 1
            return self.env.reset(**kwargs)

    if check_algorithm(algorithm).n_tables != 1:
        raise QLearnError(f"algorithm: snapshot_tables follows one table, and {algorithm} learns two")
    at = {check_range("at[]", n, 0, config.n_training_episodes, integer=True) for n in at}
    Qtable = initialize_q_table(env.observation_space, env.action_space, config.initial_value)
    finished, tables = [0], {}
    result = train(Snapshots(env), config, Qtable, algorithm=algorithm, progress=False)
    if len(result.episode_returns) in at:
        tables[len(result.episode_returns)] = Qtable.copy()
    return result, dict(sorted(tables.items()))


def _cell_corners(row, col):
    """The triangles of one grid cell, keyed by screen direction: each points from the centre to a side."""
    top_left, top_right = (col - 0.5, row - 0.5), (col + 0.5, row - 0.5)
    bottom_right, bottom_left = (col + 0.5, row + 0.5), (col - 0.5, row + 0.5)
    centre = (col, row)
    return {UP: (top_left, top_right, centre), RIGHT: (top_right, bottom_right, centre),
            DOWN: (bottom_right, bottom_left, centre), LEFT: (bottom_left, top_left, centre)}


def _grid_background(ax, env, columns=None, rows=None):
    """Draw a grid world's cells: white where the agent stands, hatched grey elsewhere, G at the goal."""
    from matplotlib.patches import Rectangle

    shape = grid_shape(env)
    if shape is None:
        raise QLearnError(f"env: {env.spec.id} states are not grid cells, so there is no grid to draw")
    roles = cell_roles(transition_table(env))
    cols = range(shape[1]) if columns is None else columns
    rows = range(shape[0]) if rows is None else rows
    for s in range(roles.size):
        row, col = divmod(s, shape[1])
        if col not in cols or row not in rows:
            continue
        stands = roles[s] == "stand"
        ax.add_patch(Rectangle((col - 0.5, row - 0.5), 1, 1, facecolor="white" if stands else "0.75",
                               hatch=None if stands else "//", edgecolor="0.6", lw=0.8))
        if roles[s] in ("goal", "end"):
            ax.text(col, row, "G" if roles[s] == "goal" else "H", ha="center", va="center", weight="bold")
    ax.set(xlim=(cols[0] - 0.5, cols[-1] + 0.5), ylim=(rows[-1] + 0.5, rows[0] - 0.5), aspect="equal",
           xticks=list(cols), yticks=list(rows), xlabel="column", ylabel="row")
    return shape, roles


def plot_q_triangles(ax: Axes, Qtable: np.ndarray, env: gym.Env, states: Sequence[int] | None = None,
                     norm: Normalize | None = None, cmap: str = "viridis", outline: Sequence[int] = (),
                     write: bool = False, columns: Sequence[int] | None = None,
                     rows: Sequence[int] | None = None) -> PolyCollection:
    """Every Q(s, a) of a grid world as a triangle of its cell, pointing the way the action moves.

    states: the cells to fill (default: every cell the agent stands on); outline: cells to
    frame in orange; write: print each value in its triangle; columns, rows: the part of the
    grid to show. Returns the PolyCollection, for a colour bar.
    """
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Rectangle

    shape, roles = _grid_background(ax, env, columns, rows)
    Qtable = np.asarray(Qtable, dtype=float)
    arrows_of = ARROWS[type(env.unwrapped).__name__]
    filled = np.flatnonzero(roles == "stand") if states is None else np.asarray(states, dtype=int)
    triangles, values = [], []
    for s in filled:
        row, col = divmod(int(s), shape[1])
        if (columns is not None and col not in columns) or (rows is not None and row not in rows):
            continue
        corners = _cell_corners(row, col)
        for a, direction in enumerate(arrows_of):
            triangles.append(corners[direction])
            values.append(Qtable[s, a])
            if write:
                dx, dy = direction
                ax.text(col + 0.3 * dx, row - 0.3 * dy, f"{Qtable[s, a]:.3g}", ha="center", va="center",
                        fontsize=10, bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                                          "alpha": 0.8})
    polys = PolyCollection(triangles, array=np.array(values), cmap=cmap, norm=norm, edgecolor="0.3",
                           linewidth=0.3)
    ax.add_collection(polys)
    for s in outline:
        row, col = divmod(int(s), shape[1])
        ax.add_patch(Rectangle((col - 0.5, row - 0.5), 1, 1, fill=False, edgecolor=OKABE_ITO[1], lw=2.2))
    return polys


ACTION_NAMES = {"CliffWalkingEnv": ("up", "right", "down", "left"),
                "FrozenLakeEnv": ("left", "down", "right", "up")}
"""The actions' names, per grid world."""


def _action_name(env, action):
    names = ACTION_NAMES.get(type(env.unwrapped).__name__)
    return names[action] if names else f"action {action}"


def _curved_arrow(ax, start, end, text, color, rad=0.6):
    """An arrow between two points, bowed to one side so that it hides no number, with its label."""
    ax.annotate("", xy=end, xytext=start,
                arrowprops={"arrowstyle": "-|>", "color": color, "lw": 2,
                            "connectionstyle": f"arc3,rad={rad}", "shrinkA": 8, "shrinkB": 8})
    ax.text(max(start[0], end[0]) + 0.45, (start[1] + end[1]) / 2, text, color=color, ha="left",
            va="center", fontsize=9, bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": color})


def plot_td_update(Qtable: np.ndarray, env: gym.Env, state: int, action: int, reward: float, new_state: int,
                   learning_rate: float, discount_factor: float, columns: Sequence[int] = range(3),
                   rows: Sequence[int] = range(1, 4)) -> Figure:
    """One Q-learning update drawn on the grid (the cell, the next state's row) and on a number line.

    The numbers come from q_learning_update itself, run on a copy of Qtable.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize
    from matplotlib.patches import Polygon

    from ..tabular import q_learning_update

    Qtable = np.asarray(Qtable, dtype=float)
    after = Qtable.copy()
    delta = q_learning_update(after, state, action, reward, new_state, False, learning_rate, discount_factor)
    old, new, target = Qtable[state, action], after[state, action], Qtable[state, action] + delta
    best_action = int(np.argmax(Qtable[new_state]))
    best = float(Qtable[new_state, best_action])
    fig, (grid, line) = plt.subplots(2, 1, figsize=(8, 7), height_ratios=[2.2, 1], layout="constrained")
    shape = grid_shape(env)
    values = np.concatenate([Qtable[new_state], Qtable[state]])
    norm = Normalize(min(values.min(), new) - 0.5, values.max() + 0.5)
    polys = plot_q_triangles(grid, Qtable, env, states=[state, new_state], norm=norm, write=True,
                             columns=columns, rows=rows)
    fig.colorbar(polys, ax=grid, shrink=0.8, label="Q(s, a): one triangle per action")
    arrows_of = ARROWS[type(env.unwrapped).__name__]
    (r0, c0), (r1, c1) = divmod(state, shape[1]), divmod(new_state, shape[1])
    corners = _cell_corners(r1, c1)[arrows_of[best_action]]
    grid.add_patch(Polygon(corners, fill=False, edgecolor=OKABE_ITO[1], lw=3))
    corners = _cell_corners(r0, c0)[arrows_of[action]]
    grid.add_patch(Polygon(corners, fill=False, edgecolor=OKABE_ITO[0], lw=3))
    _curved_arrow(grid, (c0 + 0.5, r0), (c1 + 0.5, r1), f"s = {state}, a = {_action_name(env, action)}\n"
                  f"reward r = {reward:g}, lands on s' = {new_state}", OKABE_ITO[0])
    grid.text(c1 + 0.62, r1 - 0.6, f"max Q(s', .) = {best:g}\n(framed in orange)", color=OKABE_ITO[1],
              fontsize=9, ha="left", va="center")
    grid.text(c0 - 0.45, r0 + 0.45, "s", fontsize=11, weight="bold", va="bottom")
    grid.text(c1 - 0.45, r1 + 0.45, "s'", fontsize=11, weight="bold", va="bottom")
    grid.set_title("one step of experience, and the two rows of the Q-table it touches", fontsize=10)
    marks = [(old, "old Q(s, a)", OKABE_ITO[0], "o"), (target, "target", OKABE_ITO[1], "*"),
             (new, "new Q(s, a)", OKABE_ITO[2], "D")]
    for x, label, color, marker in marks:
        line.plot([x], [0], marker=marker, color=color, ms=13, ls="none")
        line.text(x, -0.3, f"{label}\n{x:.5g}", ha="center", va="top", color=color, fontsize=9)
    line.axhline(0, color="0.6", lw=1, zorder=0)
    line.annotate("", xy=(target, 0.55), xytext=(old, 0.55),
                  arrowprops={"arrowstyle": "<->", "color": OKABE_ITO[1], "lw": 1.5})
    line.text((old + target) / 2, 0.72, f"TD error = target - old = {delta:.4g}", ha="center",
              color=OKABE_ITO[1], fontsize=9)
    line.annotate("", xy=(new, 0.2), xytext=(old, 0.2),
                  arrowprops={"arrowstyle": "-|>", "color": OKABE_ITO[2], "lw": 1.5})
    line.text((old + new) / 2, 0.32, f"alpha x TD error = {learning_rate:g} x {delta:.4g} = "
              f"{learning_rate * delta:.4g}", ha="center", color=OKABE_ITO[2], fontsize=9)
    pad = 0.2 * abs(target - old) + 0.1
    line.set(xlim=(min(old, target) - pad, max(old, target) + pad), ylim=(-1.1, 1.0), yticks=[],
             xlabel="value of taking a in s",
             title=f"target = r + gamma x max Q(s', .) = {reward:g} + {discount_factor:g} x ({best:g}) "
                   f"= {target:.5g}")
    return fig


def plot_table_filling(snapshots: Mapping[int, np.ndarray], env: gym.Env, episodes: Sequence[int],
                       ncols: int = 3) -> Figure:
    """Small multiples of a Q-table after each of `episodes` (every Q(s, a) a triangle, one colour scale).

    snapshots holds the table after n finished episodes (snapshot_tables makes them); the
    cells whose row changed during episode n (between snapshots n - 1 and n) are framed.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import SymLogNorm

    missing = [n for n in episodes if n not in snapshots or n - 1 not in snapshots]
    if missing:
        raise QLearnError(f"snapshots must hold the tables after n - 1 and n episodes for each n in "
                          f"episodes; missing for {missing}")
    low = min(float(np.min(snapshots[n])) for n in episodes)
    norm = SymLogNorm(linthresh=1.0, vmin=min(low, -1.0), vmax=0.0)
    nrows = -(-len(episodes) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 2.3 * nrows), layout="constrained",
                             squeeze=False)
    for ax, n in zip(axes.flat, episodes):
        changed = np.flatnonzero((snapshots[n] != snapshots[n - 1]).any(axis=1))
        polys = plot_q_triangles(ax, snapshots[n], env, norm=norm, outline=changed)
        ax.set_title(f"after episode {n}: {len(changed)} cells changed (framed)", fontsize=10)
    for ax in axes.flat[len(episodes):]:
        ax.set_visible(False)
    fig.colorbar(polys, ax=axes, shrink=0.9, label="Q(s, a), one triangle per action (log scale below -1)")
    return fig


def plot_schedule_and_returns(result: TrainingResult, window: int = 50) -> Figure:
    """Epsilon per episode beside each episode's reward and length: what exploring does to training."""
    import matplotlib.pyplot as plt

    episodes = np.arange(len(result.episode_returns))
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.6), layout="constrained", sharex=True)
    axes[0].plot(episodes, result.epsilons, color=OKABE_ITO[0])
    axes[0].set(title="epsilon: the chance of a random action", ylabel="epsilon", ylim=(0, 1.05))
    for ax, values, title, ylabel in [
            (axes[1], result.episode_returns, "reward of each training episode", "sum of rewards"),
            (axes[2], result.episode_lengths, "length of each training episode", "steps")]:
        ax.plot(episodes, values, ".", ms=2, color="0.6", label="each episode")
        smooth = moving_average(values, window)
        used = min(window, max(len(values), 1))
        ax.plot(np.arange(len(smooth)) + used - 1, smooth, color=OKABE_ITO[5],
                label=f"moving average of {used}")
        ax.set(title=title, ylabel=ylabel)
        ax.legend(loc="lower right" if ax is axes[1] else "lower left", fontsize=8)
    for ax in axes:
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
    return fig


def plot_learned_and_earned(ax: Axes, result: TrainingResult, checkpoints: Sequence[int],
                            greedy: Sequence[float], window: int = 100, best: float | None = None) -> Axes:
    """The greedy score at checkpoints (what was learned) over the training reward (what was earned)."""
    smooth = moving_average(result.episode_returns, window)
    used = min(window, max(len(result.episode_returns), 1))
    ax.plot(np.arange(len(smooth)) + used, smooth, color=OKABE_ITO[0],
            label=f"training reward, moving average of {used} episodes (random moves included)")
    ax.plot(checkpoints, greedy, "o-", ms=4, drawstyle="steps-post", color=OKABE_ITO[1],
            label="greedy evaluation of the table at that point (no random moves)")
    if best is not None:
        ax.axhline(best, color="black", ls=":", lw=1.5, label=f"best possible, {best:g}")
    ax.set(xlabel="episodes trained", ylabel="reward per episode",
           title="what was learned (greedy evaluation) against what was earned (training)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    return ax


def plot_td_error_histograms(ax: Axes, errors: Mapping[str, np.ndarray], bins: int = 60) -> Axes:
    """Histograms of signed TD errors, one outline per label, counted on a log scale."""
    low = min(float(np.min(e)) for e in errors.values())
    high = max(float(np.max(e)) for e in errors.values())
    edges = np.linspace(low, high, bins + 1)
    for (label, values), color in zip(errors.items(), OKABE_ITO):
        values = np.asarray(values, dtype=float)
        ax.hist(values, bins=edges, histtype="step", lw=2, color=color,
                label=f"{label}: mean {values.mean():.3f}, mean size {np.abs(values).mean():.3f}")
    ax.axvline(0, color="0.4", lw=1)
    ax.set(yscale="log", xlabel="TD error of one update (target - old value)", ylabel="updates (log scale)",
           title="signed TD errors: errors of both signs cancel in a signed average")
    ax.legend(fontsize=8)
    return ax


def three_targets(Qtable: np.ndarray, state: int, action: int, reward: float, new_state: int, new_action: int,
                  epsilon: float, discount_factor: float) -> dict[str, float]:
    """{algorithm: its target} for one transition, each from the package's own update rule on a copy."""
    from ..tabular import expected_sarsa_update, q_learning_update, sarsa_update

    step = {"state": state, "action": action, "reward": reward, "new_state": new_state, "terminated": False,
            "learning_rate": 1.0, "discount_factor": discount_factor}
    old = float(Qtable[state][action])
    return {"q_learning": old + q_learning_update(np.array(Qtable, dtype=float), **step),
            "sarsa": old + sarsa_update(np.array(Qtable, dtype=float), new_action=new_action, **step),
            "expected_sarsa": old + expected_sarsa_update(np.array(Qtable, dtype=float), epsilon=epsilon,
                                                          **step)}


def plot_three_targets(Qtable: np.ndarray, env: gym.Env, state: int, action: int, reward: float,
                       new_state: int, new_action: int, epsilon: float, discount_factor: float,
                       columns: Sequence[int] = range(5), rows: Sequence[int] = range(1, 4)) -> Figure:
    """One transition on the grid, and the targets Q-learning, SARSA and Expected SARSA build from it."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize

    targets = three_targets(Qtable, state, action, reward, new_state, new_action, epsilon, discount_factor)
    row = np.asarray(Qtable[new_state], dtype=float)
    fig, (grid, line) = plt.subplots(2, 1, figsize=(9, 7.2), height_ratios=[2, 1.3], layout="constrained")
    shape = grid_shape(env)
    polys = plot_q_triangles(grid, Qtable, env, states=[new_state], write=True, columns=columns, rows=rows,
                             norm=Normalize(row.min(), row.max()))
    fig.colorbar(polys, ax=grid, shrink=0.8, label="Q(s', a'): one triangle per action")
    (r0, c0), (r1, c1) = divmod(state, shape[1]), divmod(new_state, shape[1])
    grid.annotate("", xy=(c1 - 0.45, r1), xytext=(c0, r0),
                  arrowprops={"arrowstyle": "-|>", "color": OKABE_ITO[0], "lw": 2.5})
    grid.text(c0, r0 - 0.3, f"s = {state}", ha="center", fontsize=10, weight="bold", color=OKABE_ITO[0])
    grid.text(c1, r1 - 0.62, f"s' = {new_state}", ha="center", fontsize=10, weight="bold")
    grid.text(c0 + 0.1, r0 + 0.25, f"a = {_action_name(env, action)}\nr = {reward:g}", ha="center", va="top",
              fontsize=9, color=OKABE_ITO[0])
    dx, dy = ARROWS[type(env.unwrapped).__name__][new_action]
    grid.annotate("", xy=(c1 + 0.9 * dx, r1 - 0.9 * dy), xytext=(c1 + 0.45 * dx, r1 - 0.45 * dy),
                  arrowprops={"arrowstyle": "-|>", "color": OKABE_ITO[3], "lw": 2.5, "ls": "--"})
    grid.text(c1 + 0.9 * dx + 0.3, r1 - 0.9 * dy, f"a' = {_action_name(env, new_action)}: the next action,\n"
              "drawn at random this time", color=OKABE_ITO[3], fontsize=9, va="center",
              bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": OKABE_ITO[3]})
    grid.set_title(f"one transition, s = {state} to s' = {new_state}, and the row Q(s', .) that every "
                   "target reads", fontsize=10)
    n = len(row)
    formulas = {
        "q_learning": ("Q-learning\nr + gamma max Q(s', .)", row.max()),
        "sarsa": ("SARSA\nr + gamma Q(s', a')", row[new_action]),
        "expected_sarsa": (f"Expected SARSA\nr + gamma [eps/{n} sum Q(s', .)\n+ (1 - eps) max Q(s', .)]",
                           targets["expected_sarsa"] - reward),
    }
    names = list(targets)[::-1]
    for i, name in enumerate(names):
        value = targets[name]
        color = OKABE_ITO[list(targets).index(name)]
        line.barh(i, value, color=color, alpha=0.85)
        future = formulas[name][1] if name != "expected_sarsa" else (targets[name] - reward) / discount_factor
        line.text(0, i, f"{reward:g} + {discount_factor:g} x ({future:.4g}) = {value:.4g}  ", ha="right",
                  va="center", fontsize=9, bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": color})
    line.set(yticks=range(len(names)), yticklabels=[formulas[n][0] for n in names],
             xlabel="target: what this one transition says Q(s, a) is worth",
             title=f"three targets from one transition (epsilon = {epsilon:g}, gamma = {discount_factor:g})")
    line.grid(alpha=0.3, axis="x")
    return fig


def plot_state_values(ax: Axes, V: np.ndarray, env: gym.Env, path: Sequence[int] | None = None,
                      title: str = "", norm: Normalize | None = None, cmap: str = "cividis") -> AxesImage:
    """A grid world's state values as a heat map with each value written in its cell, and a path over it.

    Returns the image, for a colour bar.
    """
    import matplotlib.pyplot as plt

    shape = grid_shape(env)
    if shape is None:
        raise QLearnError(f"env: {env.spec.id} states are not grid cells, so there is no grid to draw")
    roles = cell_roles(transition_table(env))
    values = np.ma.masked_array(np.asarray(V, dtype=float), mask=roles != "stand")
    image = ax.imshow(values.reshape(shape), cmap=plt.get_cmap(cmap).with_extremes(bad="lightgrey"),
                      norm=norm)
    middle = (image.norm.vmin + image.norm.vmax) / 2
    for s in np.flatnonzero(roles == "stand"):
        row, col = divmod(int(s), shape[1])
        ax.text(col, row, f"{V[s]:.1f}", ha="center", va="center", fontsize=7.5, zorder=3,
                color="black" if V[s] > middle else "white")
    for s in np.flatnonzero(roles == "goal"):
        row, col = divmod(int(s), shape[1])
        ax.text(col, row, "G", ha="center", va="center", weight="bold")
    if path is not None:
        rows, cols = np.divmod(np.asarray(path), shape[1])
        ax.plot(cols, rows + 0.3, color=OKABE_ITO[1], lw=2.5, zorder=2, label="the path it means to walk")
        ax.legend(loc="upper left", bbox_to_anchor=(0, -0.18), fontsize=8, frameon=False)
    ax.set(title=title, xticks=range(shape[1]), yticks=range(shape[0]), xlabel="column", ylabel="row")
    return image


def plot_worlds(worlds: Mapping[str, gym.Env], seed: int = 0) -> Figure:
    """Each world as Gymnasium draws it after reset(seed), side by side.

    worlds: {title: an env made with render_mode="rgb_array"}.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(worlds), figsize=(4.6 * len(worlds), 3.4), layout="constrained",
                             squeeze=False)
    for ax, (title, env) in zip(axes[0], worlds.items()):
        if getattr(env, "render_mode", None) != "rgb_array":
            raise QLearnError(f"worlds: {title!r} must be made with render_mode='rgb_array'")
        env.reset(seed=seed)
        ax.imshow(env.render())
        ax.set(title=title, xticks=[], yticks=[])
    return fig


def plot_slips(env: gym.Env, state: int, columns: Sequence[int] | None = None,
               rows: Sequence[int] | None = None) -> Figure:
    """Where each action can take the agent from one cell of a slippery grid: one panel per action.

    Each arrow is an outcome with its probability and reward, read from the world's model; a
    move that falls is dashed, in vermillion.
    """
    import matplotlib.pyplot as plt

    model = transition_table(env)
    shape = grid_shape(env)
    arrows_of = ARROWS[type(env.unwrapped).__name__]
    n = model.n_actions
    fig, axes = plt.subplots(1, n, figsize=(3.3 * n, 3.2), layout="constrained")
    row, col = divmod(state, shape[1])
    for a, ax in enumerate(axes):
        _grid_background(ax, env, columns, rows)
        ax.text(col, row, "s", ha="center", va="center", weight="bold", fontsize=12)
        falls = 0.0
        for p, reward, direction in _outcomes(model, state, a, arrows_of, shape):
            dx, dy = direction
            fall = reward <= -100
            falls += p * fall
            color = OKABE_ITO[5] if fall else OKABE_ITO[0]
            width = 4.2 if direction == arrows_of[a] else 2.2  # the intended way is thick
            ax.annotate("", xy=(col + 0.85 * dx, row - 0.85 * dy), xytext=(col + 0.2 * dx, row - 0.2 * dy),
                        arrowprops={"arrowstyle": "-|>", "color": color, "lw": width,
                                    "ls": "--" if fall else "-"})
            ax.text(col + 0.62 * dx + 0.28 * dy, row - 0.62 * dy + 0.28 * dx, f"{p:.2g}\n{reward:g}",
                    ha="center", va="center", fontsize=8, color=color)
        ax.set_title(f"{_action_name(env, a)}: falls with probability {falls:.2g}", fontsize=10)
    fig.suptitle(f"from cell {state}: each move goes its own way (thick) or slips to either side",
                 fontsize=11)
    return fig


def _outcomes(model, state, action, arrows_of, shape):
    """(probability, reward, screen direction) of each outcome of a move that goes its way or to either side.

    An outcome belongs to a direction when it lands on the cell that way (on the cell itself
    against a wall); a cell nobody stands on (the cliff) sends the agent elsewhere, so the
    outcomes left over after that belong to those directions.
    """
    roles = cell_roles(model)
    n = len(arrows_of)
    row, col = divmod(state, shape[1])
    left = list(np.flatnonzero(model.prob[state, action] > 0))
    found, pending = [], []
    for d in ((action - 1) % n, action, (action + 1) % n):
        dx, dy = arrows_of[d]
        r, c = row - dy, col + dx
        target = r * shape[1] + c if 0 <= r < shape[0] and 0 <= c < shape[1] else state
        match = [i for i in left if model.next_state[state, action, i] == target]
        if match and roles[target] != "never":
            left.remove(match[0])
            found.append((match[0], arrows_of[d]))
        else:
            pending.append(arrows_of[d])
    if len(left) != len(pending):
        raise QLearnError(f"state {state}, action {action}: the moves do not go their way or to either side "
                          "(plot_slips draws a slippery grid world)")
    found += list(zip(left, pending))
    return [(float(model.prob[state, action, i]), float(model.reward[state, action, i]), d) for i, d in found]


def plot_run_means(ax: Axes, run_means: Sequence[float], ci95: tuple[float, float],
                   references: Mapping[str, float | None], title: str) -> Axes:
    """Each run's mean greedy return as a dot, the 95 % interval of the mean as a bar, and reference lines."""
    run_means = np.asarray(run_means, dtype=float)
    spread = np.linspace(-0.25, 0.25, len(run_means)) if len(run_means) > 1 else np.zeros(1)
    ax.plot(spread, run_means, "o", color=OKABE_ITO[0], alpha=0.8,
            label=f"each run's mean ({len(run_means)} runs)")
    low, high = ci95
    ax.errorbar([0.5], [(low + high) / 2], yerr=[[(high - low) / 2]], fmt="s", color=OKABE_ITO[1], capsize=8,
                lw=2, label="mean of all, with its 95 % interval")
    for (label, value), style, color in zip(references.items(), (":", "--", "-."), OKABE_ITO[2:]):
        if value is not None:
            ax.axhline(value, ls=style, color=color, lw=1.6, label=f"{label}: {value:.3g}")
    ax.set(xlim=(-0.6, 0.9), xticks=[], ylabel="greedy return per episode", title=title)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7.5, loc="best")
    return ax


def plot_start_sweep(ax: Axes, starts: Sequence[float], scores: Sequence[float], line: float | None = None,
                     line_label: str = "") -> Axes:
    """A greedy learner's evaluation against the value its table starts at, with a dividing line."""
    ax.plot(starts, scores, "o-", color=OKABE_ITO[0], label="greedy evaluation after training")
    if line is not None:
        ax.axvline(line, color=OKABE_ITO[5], ls="--", lw=1.6, label=line_label or f"{line:g}")
    ax.set(xlabel="initial Q, the value every cell of the table starts at",
           ylabel="greedy return per episode",
           title="a greedy learner (epsilon 0): where the table starts decides whether it explores")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


# --- chapter 11: the capstone's grade, its runs and its discounts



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


# --- chapters 10-12: maximization bias, Double Q-learning, and CartPole cut into bins



def _estimate_pair(first, second) -> tuple[np.ndarray, np.ndarray]:
    """first and second as float arrays of one shape, trials x actions, else QLearnError."""
    first, second = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    if first.ndim != 2 or first.shape != second.shape or first.shape[1] < 2:
        raise QLearnError(f"first and second must be trials x actions arrays of one shape, with 2+ "
                          f"actions; got {first.shape} and {second.shape}")
    return first, second


def plot_max_of_estimates(ax: Axes, first, second, true_value: float) -> Axes:
    """Histograms over trials: one action's estimate, the max over all actions, and the double estimate.

    first and second hold two independent sets of estimates (trials x actions) of actions that
    are all worth true_value. The max reads first alone; the double estimate picks the action
    with first and reads its value in second, as Double Q-learning's two tables do.
    """
    first, second = _estimate_pair(first, second)
    picked = second[np.arange(len(first)), first.argmax(axis=1)]
    series = [("one action's estimate", first[:, 0], "-"),
              (f"max of the {first.shape[1]} estimates (Q-learning's target)", first.max(axis=1), "-"),
              ("double estimate: pick with one set, value with the other", picked, "--")]
    edges = np.linspace(min(v.min() for _, v, _ in series), max(v.max() for _, v, _ in series), 61)
    for (label, values, style), colour, kind in zip(series, SAFE_COLOURS, ("stepfilled", "step", "step")):
        ax.hist(values, bins=edges, weights=np.full(len(values), 100 / len(values)), histtype=kind,
                alpha=0.35 if kind == "stepfilled" else 1, lw=2, ls=style, color=colour,
                label=f"{label}: mean {values.mean():+.2f}")
    ax.axvline(true_value, color="black", ls=":", lw=2, label=f"true value of every action: {true_value:g}")
    ax.set(xlabel="estimated value of the best action", ylabel="% of trials",
           title=f"The max of {first.shape[1]} fair estimates is too high ({len(first):,} trials)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return ax


def _arrow(ax: Axes, start, end, text: str = "", bend: float = 0.0, colour: str = "black",
           offset: tuple[float, float] = (0.0, 0.15), shrink: float = 22) -> None:
    """An arrow from start to end (stopping `shrink` points short of each), its label beside the middle."""
    ax.annotate("", xy=end, xytext=start, arrowprops={
        "arrowstyle": "-|>", "color": colour, "lw": 1.5, "shrinkA": shrink, "shrinkB": shrink,
        "connectionstyle": f"arc3,rad={bend}"})
    if text:
        middle = (np.add(start, end) / 2) + np.array(offset)
        ax.text(*middle, text, ha="center", va="center", fontsize=9, color=colour)


def draw_maximization_bias_world(ax: Axes, n_actions_b: int = 10, mean: float = -0.1,
                                 std: float = 1.0) -> Axes:
    """Sutton & Barto's Example 6.7 as a diagram: A, B, the two ends, and every move's reward."""
    from matplotlib.patches import Circle, Rectangle

    n_actions_b = check_range("n_actions_b", n_actions_b, 2, 1000, integer=True)
    spots = {"end (left)": (0.0, 0.0), "B": (2.0, 0.0), "A": (4.0, 0.0), "end (right)": (6.0, 0.0)}
    for name, (x, y) in spots.items():
        if name.startswith("end"):
            ax.add_patch(Rectangle((x - 0.3, y - 0.3), 0.6, 0.6, facecolor="lightgrey", edgecolor="black"))
            ax.text(x, y, "end", ha="center", va="center", fontsize=10)
        else:
            ax.add_patch(Circle((x, y), 0.35, facecolor="white", edgecolor="black", lw=2))
            ax.text(x, y, name, ha="center", va="center", fontsize=14, weight="bold")
    _arrow(ax, spots["A"], spots["end (right)"], "right\nreward 0", colour=SAFE_COLOURS[0], offset=(0, 0.35))
    _arrow(ax, spots["A"], spots["B"], "left\nreward 0", colour=SAFE_COLOURS[1], offset=(0, 0.35))
    for bend in np.linspace(-0.6, 0.6, 5):  # a fan for B's many actions
        _arrow(ax, spots["B"], spots["end (left)"], bend=float(bend), colour="grey")
    ax.text(1.0, -0.95, f"any of B's {n_actions_b} actions:\nreward drawn from Normal(mean {mean:g}, "
            f"sd {std:g})", ha="center", va="top", fontsize=9)
    ax.text(4.0, -0.95, "start here, every episode", ha="center", va="top", fontsize=9)
    ax.set(xlim=(-0.6, 6.6), ylim=(-1.7, 1.1), aspect="equal",
           title="MaximizationBias-v0 (Sutton & Barto, Example 6.7): left is worse on average")
    ax.axis("off")
    return ax


def plot_who_picks_who_values(axes: Sequence[Axes], row_a, row_b, true_value: float | None = None) -> int:
    """Two bar charts of one state's values: table A picks its best action, table B says what it is worth.

    Returns the picked action. The left panel also names Q-learning's target, A's own max.
    """
    row_a, row_b = (np.asarray(r, dtype=float).reshape(1, -1) for r in (row_a, row_b))
    row_a, row_b = (r[0] for r in _estimate_pair(row_a, row_b))
    if len(axes) != 2:
        raise QLearnError(f"axes must be 2 Axes, one per table; got {len(axes)}")
    best = int(np.argmax(row_a))
    actions = np.arange(len(row_a))
    for ax, row, name, colour, hatch in zip(axes, (row_a, row_b), "AB", SAFE_COLOURS[1::-1], ("//", "..")):
        colours = ["lightgrey"] * len(row)
        colours[best] = colour
        bars = ax.bar(actions, row, color=colours, edgecolor="black")
        bars[best].set_hatch(hatch)
        if true_value is not None:
            ax.axhline(true_value, color="black", ls=":", lw=1.5, label=f"true value: {true_value:g}")
            ax.legend(fontsize=8, loc="lower right")
        ax.axhline(0, color="black", lw=0.8)
        ax.set(xticks=actions, xlabel="action in this state", ylabel=f"Q_{name}(s', a)")
        ax.grid(alpha=0.3, axis="y")
    axes[0].set_title(f"Table A picks: its highest is action {best}\n"
                      f"(Q-learning would use this max, {row_a[best]:+.2f})", fontsize=10)
    axes[1].set_title(f"Table B values action {best}: {row_b[best]:+.2f}\n"
                      f"(the target uses this number)", fontsize=10)
    low, high = min(row_a.min(), row_b.min(), 0), max(row_a.max(), row_b.max(), 0)
    for ax in axes:
        ax.set_ylim(low - 0.15 * (high - low), high + 0.15 * (high - low))
    return best


def plot_values_along(ax: Axes, positions: Sequence[int], curves: Mapping[str, np.ndarray],
                      exact: np.ndarray | None = None, xlabel: str = "column") -> Axes:
    """Mean over runs of the values at some cells, {label: runs x cells}, with a 25-75 % band."""
    positions = np.asarray(positions)
    for (label, runs), colour in zip(curves.items(), SAFE_COLOURS):
        runs = np.atleast_2d(np.asarray(runs, dtype=float))
        if runs.shape[1] != len(positions):
            raise QLearnError(f"curves[{label!r}] must have one column per position ({len(positions)}); "
                              f"got {runs.shape[1]}")
        ax.plot(positions, runs.mean(axis=0), marker="o", color=colour,
                label=f"{label} (mean of {len(runs)} runs)")
        low, high = np.percentile(runs, [25, 75], axis=0)
        ax.fill_between(positions, low, high, color=colour, alpha=0.2)
    if exact is not None:
        ax.plot(positions, exact, color="black", ls="--", marker="x", label="exact (value iteration)")
    ax.set(xticks=positions, xlabel=xlabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, title="band: 25-75 % of runs", title_fontsize=8)
    return ax


def draw_cartpole(ax: Axes, observation, x_threshold: float = 2.4, theta_threshold: float = 0.2095) -> Axes:
    """A cart and its pole drawn at one CartPole observation, each of its four numbers labelled."""
    from matplotlib.patches import Arc, Rectangle

    x, x_dot, theta, theta_dot = (float(v) for v in np.asarray(observation, dtype=float).ravel()[:4])
    length, top = 1.6, 0.3
    ax.plot([-x_threshold - 0.4, x_threshold + 0.4], [0, 0], color="black", lw=2)
    for edge in (-x_threshold, x_threshold):
        ax.plot([edge, edge], [-0.1, 0.5], color="grey", ls="--", lw=1)
    ax.text(x_threshold, 0.55, f"the episode ends\nbeyond ±{x_threshold:g} m", ha="center", fontsize=8)
    ax.add_patch(Rectangle((x - 0.35, 0), 0.7, top, facecolor=SAFE_COLOURS[0], edgecolor="black"))
    tip = (x + length * np.sin(theta), top + length * np.cos(theta))
    ax.plot([x, x], [top, top + length], color="grey", ls=":", lw=1)
    ax.plot([x, tip[0]], [top, tip[1]], color=SAFE_COLOURS[1], lw=6, solid_capstyle="round")
    low, high = sorted((90.0, 90.0 - np.degrees(theta)))
    ax.add_patch(Arc((x, top), 1.2, 1.2, theta1=low, theta2=high, color="black", lw=1.5))
    side = 1 if theta >= 0 else -1
    ax.text(x + side * 0.75, top + 0.7, f"pole angle\n{theta:+.3f} rad", fontsize=9,
            ha="left" if side > 0 else "right")
    ax.annotate("", xy=(x + 0.8 * np.sign(x_dot or 1), top / 2), xytext=(x, top / 2),
                arrowprops={"arrowstyle": "-|>", "color": SAFE_COLOURS[2], "lw": 2})
    ax.text(x, -0.35, f"cart position {x:+.2f} m, cart velocity {x_dot:+.2f} m/s", ha="center",
            fontsize=9, color="black")
    turn = np.sign(theta_dot or 1) * 0.5  # the tip moves across the pole, this way
    ax.annotate("", xy=(tip[0] + turn * np.cos(theta), tip[1] - turn * np.sin(theta)), xytext=tip,
                arrowprops={"arrowstyle": "-|>", "color": SAFE_COLOURS[3], "lw": 2})
    ax.text(tip[0], tip[1] + 0.2, f"angular velocity {theta_dot:+.2f} rad/s", ha="center", fontsize=9)
    ax.text(-x_threshold, 0.55, "actions: 0 pushes the cart left,\n1 pushes it right", ha="center",
            fontsize=8)
    ax.set(xlim=(-x_threshold - 0.6, x_threshold + 0.6), ylim=(-0.6, top + length + 0.5), aspect="equal",
           title=f"CartPole's observation: four real numbers (the pole falls past "
                 f"±{np.degrees(theta_threshold):.0f}°)")
    ax.axis("off")
    return ax


def _binned(env):
    """The BinObservation of env (env itself or a wrapper inside it), else QLearnError."""
    from ..binning import BinObservation

    inner = env
    while not isinstance(inner, BinObservation):
        if not hasattr(inner, "env"):
            raise QLearnError("env must be a binned world, such as "
                              "make_env('CartPole-v1', bins=(1, 1, 6, 3))")
        inner = inner.env
    return inner


def _plane_dims(binned, dims) -> tuple[int, int]:
    """dims as two distinct observation dimensions of the binned world."""
    n = len(binned.bins)
    dims = tuple(int(check_range(f"dims[{i}]", d, 0, n - 1, integer=True)) for i, d in enumerate(dims))
    if len(dims) != 2 or dims[0] == dims[1]:
        raise QLearnError(f"dims must be two different dimensions in 0..{n - 1}; got {dims}")
    return dims


def _plane_cells(binned, dims) -> np.ndarray:
    """The cell number of each (bin of dims[0], bin of dims[1]) when every other dimension has 1 bin."""
    others = [d for d in range(len(binned.bins)) if d not in dims]
    if any(binned.bins[d] > 1 for d in others):
        raise QLearnError(f"bins {binned.bins}: every dimension but {dims} must have 1 bin, so that the "
                          "plane holds the whole table")
    centres = [(e[:-1] + e[1:]) / 2 for e in map(binned.edges, dims)]
    point = np.array([np.mean(r) for r in binned.ranges])
    cells = np.zeros((len(centres[0]), len(centres[1])), dtype=int)
    for (i, j), _ in np.ndenumerate(cells):
        point[list(dims)] = centres[0][i], centres[1][j]
        cells[i, j] = binned.cell(point)
    return cells


def plot_bins_plane(ax: Axes, env, observations, dims: Sequence[int] = (2, 3),
                    names: Sequence[str] = ("pole angle (rad)", "angular velocity (rad/s)"),
                    trajectory=None) -> Axes:
    """Two observation dimensions with the bin edges of a binned world, the observations met, one episode.

    Each cell carries its number when every other dimension has a single bin.
    """
    from matplotlib.patches import Rectangle

    binned = _binned(env)
    dims = _plane_dims(binned, dims)
    points = np.atleast_2d(np.asarray(observations, dtype=float))[:, dims]
    ax.scatter(*points.T, s=3, alpha=0.15, color=SAFE_COLOURS[4], label=f"{len(points):,} observations met")
    (x0, x1), (y0, y1) = (binned.ranges[d] for d in dims)
    for x in binned.edges(dims[0])[1:-1]:
        ax.axvline(x, color="black", lw=1)
    for y in binned.edges(dims[1])[1:-1]:
        ax.axhline(y, color="black", lw=1)
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, lw=2.5, edgecolor="black",
                           label="the range cut into bins"))
    if all(binned.bins[d] == 1 for d in range(len(binned.bins)) if d not in dims):
        cells = _plane_cells(binned, dims)
        centres = [(e[:-1] + e[1:]) / 2 for e in map(binned.edges, dims)]
        for (i, j), cell in np.ndenumerate(cells):
            ax.text(centres[0][i], centres[1][j], f"cell {cell}", ha="center", va="center", fontsize=8,
                    bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.8, "lw": 0})
    if trajectory is not None:
        path = np.atleast_2d(np.asarray(trajectory, dtype=float))[:, dims]
        ax.plot(*path.T, color=SAFE_COLOURS[5], lw=1.5, marker=".", label=f"one episode ({len(path)} steps)")
        ax.plot(*path[0], marker="*", ms=14, color=SAFE_COLOURS[5], ls="none", label="its start")
    pad_x, pad_y = 0.15 * (x1 - x0), 0.15 * (y1 - y0)
    ax.set(xlim=(min(x0 - pad_x, points[:, 0].min()), max(x1 + pad_x, points[:, 0].max())),
           ylim=(min(y0 - pad_y, points[:, 1].min()), max(y1 + pad_y, points[:, 1].max())),
           xlabel=names[0], ylabel=names[1],
           title=f"{binned.bins[dims[0]]} x {binned.bins[dims[1]]} bins: all points in one box share a row")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=4)
    return ax


def plot_binned_policy(ax: Axes, env, Qtable, dims: Sequence[int] = (2, 3),
                       names: Sequence[str] = ("pole angle (rad)", "angular velocity (rad/s)"),
                       actions: Sequence[str] = ("push left", "push right")) -> Axes:
    """A binned world's greedy action in every cell of a plane, with how often training saw the cell.

    Cells never seen, or whose values are all tied, have nothing learned and stay grey.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    binned = _binned(env)
    dims = _plane_dims(binned, dims)
    cells = _plane_cells(binned, dims)
    Qtable = np.asarray(Qtable, dtype=float)
    if Qtable.shape != (binned.observation_space.n, len(actions)):
        raise QLearnError(f"Qtable must have shape ({binned.observation_space.n}, {len(actions)}): a row "
                          f"per cell, a column per action; got {Qtable.shape}")
    rows = Qtable[cells]  # bins of dims[0] x bins of dims[1] x actions
    learned = (rows.max(axis=2) > rows.min(axis=2)) & (binned.visits[cells] > 0)
    choice = np.where(learned, rows.argmax(axis=2), len(actions))
    colours = list(SAFE_COLOURS[:len(actions)]) + ["lightgrey"]
    edges = [binned.edges(d) for d in dims]
    ax.pcolormesh(edges[0], edges[1], choice.T, cmap=ListedColormap(colours), vmin=-0.5,
                  vmax=len(actions) + 0.5, edgecolors="black", linewidth=1)
    centres = [(e[:-1] + e[1:]) / 2 for e in edges]
    height = np.diff(edges[1])
    for (i, j), a in np.ndenumerate(choice):
        colour = "white" if a < len(actions) else "black"
        arrow = {0: "\u2190", 1: "\u2192"}.get(int(a), "") if len(actions) == 2 else str(a)
        ax.text(centres[0][i], centres[1][j] + 0.15 * height[j], arrow, ha="center", va="center",
                fontsize=18, color=colour)
        ax.text(centres[0][i], centres[1][j] - 0.25 * height[j], f"{binned.visits[cells[i, j]]:,} visits",
                ha="center", va="center", fontsize=8, color=colour)
    handles = [Patch(color=c, label=label) for c, label in zip(colours, [*actions, "nothing learned"])]
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    ax.set(xlabel=names[0], ylabel=names[1], xticks=edges[0], yticks=edges[1],
           title="The greedy action the table learned in each cell")
    ax.tick_params(axis="x", labelrotation=45)
    return ax


VISIT_BANDS = ((0, 1, "never"), (1, 10, "1-9"), (10, 100, "10-99"), (100, 1_000, "100-999"),
               (1_000, 10_000, "1,000-9,999"), (10_000, np.inf, "10,000+"))
"""(low, high, label): the bands of how often a cell was seen, for plot_visit_histogram."""


def plot_visit_histogram(ax: Axes, visits: Mapping[str, np.ndarray], bands=VISIT_BANDS) -> Axes:
    """Grouped bars: for each {label: visits per cell}, the share of its cells seen so many times."""
    width = 0.8 / max(len(visits), 1)
    for k, ((label, counts), colour) in enumerate(zip(visits.items(), SAFE_COLOURS)):
        counts = np.asarray(counts)
        shares = [100 * np.mean((counts >= low) & (counts < high)) for low, high, _ in bands]
        ax.bar(np.arange(len(bands)) + (k - (len(visits) - 1) / 2) * width, shares, width=width,
               color=colour, edgecolor="black", hatch=("", "//", "..", "xx")[k % 4],
               label=f"{label} ({counts.size:,} cells)")
    ax.set_xticks(range(len(bands)), [label for _, _, label in bands])
    ax.set(xlabel="times a cell was seen during training", ylabel="% of the table's cells", ylim=(0, 100),
           title="State-visit histogram: how often training saw each cell")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return ax


def plot_scores(ax: Axes, scores: Mapping[str, tuple[float, float]], n_episodes: int,
                lines: Mapping[str, float] | None = None) -> Axes:
    """Each {label: (mean, std)} of n_episodes greedy returns as a dot with its 95 % interval."""
    n_episodes = check_range("n_episodes", n_episodes, 1, np.inf, integer=True)
    labels = list(scores)
    means, stds = np.array([scores[k] for k in labels], dtype=float).reshape(-1, 2).T
    half = 1.96 * stds / np.sqrt(n_episodes)
    y = np.arange(len(labels))[::-1]
    ax.errorbar(means, y, xerr=half, fmt="o", color=SAFE_COLOURS[0], capsize=4, label="mean, 95 % interval")
    for (name, value), colour, style in zip((lines or {}).items(), SAFE_COLOURS[1:], ("--", ":", "-.")):
        ax.axvline(value, color=colour, ls=style, lw=2, label=f"{name}: {value:g}")
    ax.set_yticks(y, labels)
    ax.set(xlabel=f"greedy return (mean of {n_episodes} episodes)", title="What each table scores")
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    return ax


def plot_observed_range(ax: Axes, values, value_range: tuple[float, float], name: str) -> Axes:
    """Histogram of the values a dimension took, with the range chosen for its bins shaded."""
    values = np.asarray(values, dtype=float).ravel()
    low, high = value_range
    inside = np.mean((values >= low) & (values <= high))
    ax.hist(values, bins=60, weights=np.full(values.size, 100 / max(values.size, 1)), color=SAFE_COLOURS[0])
    ax.axvspan(low, high, color=SAFE_COLOURS[1], alpha=0.2,
               label=f"range [{low:g}, {high:g}]: {inside:.1%} inside")
    ax.set(xlabel=name, ylabel="% of observations", title=f"{name}: {values.size:,} observations")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return ax


def plot_cells_against_dimensions(ax: Axes, bins: Sequence[int] = (2, 6, 10), max_dims: int = 14,
                                  worlds: Mapping[str, int] | None = None, cap: float | None = None) -> Axes:
    """Rows of a table, b to the power d, against the number of dimensions d, on a log axis."""
    max_dims = check_range("max_dims", max_dims, 1, 100, integer=True)
    d = np.arange(1, max_dims + 1)
    for b, colour, marker in zip(bins, SAFE_COLOURS, "os^Dv"):
        ax.semilogy(d, float(b) ** d, marker=marker, color=colour, label=f"{b} bins a dimension")
    for name, dims in (worlds or {}).items():
        ax.axvline(dims, color="grey", ls=":", lw=1)
        ax.text(dims, float(max(bins)) ** max_dims, f"{name} ", rotation=90, va="top", ha="right", fontsize=8)
    if cap is not None:
        ax.axhline(cap, color="black", ls="--", lw=1.5,
                   label=f"the largest table make_env allows: {cap:,.0f} rows")
    ax.set(xlabel="dimensions of the observation", ylabel="cells = rows of the table (log scale)",
           xticks=d, title="A table grows exponentially with the dimensions")
    ax.grid(alpha=0.3, which="major")
    ax.legend(fontsize=8, loc="lower right")
    return ax


def draw_dqn(ax: Axes) -> Axes:
    """DQN's pieces as a diagram: the world, the replay memory, the network and its frozen copy."""
    from matplotlib.patches import FancyBboxPatch

    boxes = {(0.0, 2.0): "CartPole\n(4 real numbers)",
             (3.4, 2.0): "replay memory:\nthe last many steps\n(s, a, r, s', terminated)",
             (3.4, 0.0): "network Q(s, a; θ):\nreads s, gives one\nvalue per action",
             (7.8, 0.0): "target network Q⁻:\na frozen copy of θ,\nrefreshed now and then"}
    for (x, y), text in boxes.items():
        ax.add_patch(FancyBboxPatch((x - 1.1, y - 0.55), 2.2, 1.1, boxstyle="round,pad=0.05",
                                    facecolor="white", edgecolor="black", lw=1.5))
        ax.text(x, y, text, ha="center", va="center", fontsize=9)
    arrows = [((1.2, 2.0), (2.2, 2.0), "every step\nis stored", (0, 0.35)),
              ((3.4, 1.4), (3.4, 0.6), "a random handful of\nstored steps to learn from", (1.45, 0)),
              ((6.6, 0.0), (4.6, 0.0), "target:\nr + γ max Q⁻(s', ·)", (0, -0.45)),
              ((2.2, 0.0), (0.0, 1.4), "ε-greedy\naction", (-0.55, -0.35))]
    for (start, end, text, offset), colour in zip(arrows, SAFE_COLOURS):
        _arrow(ax, start, end, text, colour=colour, offset=offset, shrink=0)
    ax.set(xlim=(-1.3, 9.1), ylim=(-1.0, 2.8), aspect="equal",
           title="DQN: Q-learning with a network, a replay memory and a frozen target")
    ax.axis("off")
    return ax


def plot_error_against_samples(ax: Axes, samples: Sequence[int], errors: Mapping[str, Sequence[float]],
                               noise: Sequence[float] | None = None) -> Axes:
    """The size of each estimate's error against the rewards it averages, on log axes.

    The dashed line starts at the first curve's first error and falls as 1/sqrt(rewards), as
    noise does when an average grows. `noise`, if given, is the standard error of each measured
    error (dotted): an error below it cannot be told from luck.
    """
    samples = np.asarray(samples, dtype=float)
    for (label, values), colour, marker in zip(errors.items(), SAFE_COLOURS, "os^D"):
        values = np.abs(np.asarray(values, dtype=float))
        if values.shape != samples.shape:
            raise QLearnError(f"errors[{label!r}] must have one value per sample size ({len(samples)}); "
                              f"got {values.shape}")
        ax.loglog(samples, values, marker=marker, color=colour, label=label)
    first = np.abs(np.asarray(next(iter(errors.values())), dtype=float))[0]
    ax.loglog(samples, first / np.sqrt(samples / samples[0]), color="black", ls="--", lw=1,
              label="falls as 1 / sqrt(rewards): 10 times smaller for 100 times more")
    if noise is not None:
        ax.loglog(samples, np.asarray(noise, dtype=float), color="grey", ls=":", lw=2,
                  label="sampling noise of the measured mean (one standard error)")
    ax.set(xlabel="rewards averaged by each estimate (log scale)", ylabel="|error| (log scale)",
           title="The error of the max shrinks with more rewards, but is never 0")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return ax


def plot_traces(ax: Axes, traces: Mapping[str, Sequence[float]], limit: float | None = None,
                ylabel: str = "pole angle (rad)", title: str = "One greedy episode of each table") -> Axes:
    """Each {label: values per step} as a line against the step, with ±limit dashed: where episodes end."""
    for (label, values), colour, style in zip(traces.items(), SAFE_COLOURS, ("-", "--", ":", "-.")):
        values = np.asarray(values, dtype=float)
        ax.plot(np.arange(len(values)), values, color=colour, ls=style, lw=1.5,
                label=f"{label}: {len(values) - 1} steps")
    if limit is not None:
        for bound in (-limit, limit):
            ax.axhline(bound, color="black", ls="--", lw=1)
        ax.text(0, limit, " the episode ends beyond this line", va="bottom", fontsize=8)
    ax.set(xlabel="step", ylabel=ylabel, title=title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return ax
