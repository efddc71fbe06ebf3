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
