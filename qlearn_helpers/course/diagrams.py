"""Diagrams of chapters 1-4: the agent-environment loop, the cliff's grid, epsilon-greedy, backups.

Drawn with matplotlib patches, in the Okabe-Ito colours (safe for colour-blind readers), and
never from image files. Each function draws on the Axes (or Figure) it is given, or makes one,
and returns it. Backup diagrams follow Sutton & Barto (2nd ed., 2018): an open circle is a
state, a filled dot an action, a grey square the end of an episode.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, FancyBboxPatch, Rectangle

from ..errors import QLearnError, check_range

OKABE_ITO = {"orange": "#E69F00", "sky": "#56B4E9", "green": "#009E73", "yellow": "#F0E442",
             "blue": "#0072B2", "vermillion": "#D55E00", "purple": "#CC79A7", "black": "#000000"}
"""The Okabe-Ito palette: eight colours told apart by every common kind of colour blindness."""

ROWS, COLS = 4, 12
START, GOAL = 36, 47
CLIFF = range(37, 47)
BEST_ROUTE = (36, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 47)
"""The 13-step path: up, eleven times right, down into the goal."""


def _axes(ax, size):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=size, layout="constrained")
    return ax


def _arrow(ax, start, end, text="", color="black", style="-|>", dashed=False, rad=0.0, offset=(0, 0),
           fontsize=10):
    ax.add_patch(FancyArrowPatch(start, end, arrowstyle=style, mutation_scale=16, lw=1.8, color=color,
                                 linestyle="--" if dashed else "-",
                                 connectionstyle=f"arc3,rad={rad}", shrinkA=2, shrinkB=2))
    if text:
        middle = (np.add(start, end) / 2) + np.asarray(offset)
        ax.text(*middle, text, ha="center", va="center", fontsize=fontsize,
                bbox={"boxstyle": "round", "facecolor": "white", "edgecolor": "none", "alpha": 0.9})


# --- chapter 1: the loop and the grid ------------------------------------------------------------


def agent_environment_loop(ax: Axes | None = None, action: str = "action 0 (up)",
                           response: str = "state 24, reward -1,\nterminated False") -> Axes:
    """The agent-environment loop: the agent sends an action, the world answers with state and reward.

    action and response label the two arrows (by default, the first step up from the start).
    """
    ax = _axes(ax, (8, 3.4))
    for x, name, detail, color in ((0.02, "Agent", "sees the state,\nchooses an action", OKABE_ITO["sky"]),
                                   (0.64, "Environment", "CliffWalking-v1:\napplies the move, pays",
                                    OKABE_ITO["orange"])):
        ax.add_patch(FancyBboxPatch((x, 0.3), 0.34, 0.4, boxstyle="round,pad=0.02", facecolor=color,
                                    edgecolor="black", alpha=0.9))
        ax.text(x + 0.17, 0.58, name, ha="center", va="center", fontsize=13, weight="bold")
        ax.text(x + 0.17, 0.42, detail, ha="center", va="center", fontsize=9.5)
    _arrow(ax, (0.3, 0.72), (0.7, 0.72), f"$A_t$: {action}", rad=-0.45, offset=(0, 0.17))
    _arrow(ax, (0.7, 0.28), (0.3, 0.28), f"$S_{{t+1}}$, $R_{{t+1}}$: {response}", rad=-0.45,
           offset=(0, -0.2))
    ax.set(xlim=(0, 1), ylim=(-0.08, 1.08), title="One step of the loop: reset() once, then step(action) "
           "again and again")
    ax.axis("off")
    return ax


def _cell(state):
    row, col = divmod(int(state), COLS)
    return col, row


def cliff_grid(ax: Axes | None = None, path: Sequence[int] | None = None, numbers: bool = True,
               totals: bool = True, title: str = "CliffWalking-v1: 4 rows x 12 columns, one state per cell",
               label: bool = True) -> Axes:
    """The cliff's 48 cells with their state numbers: start S, goal G, the cliff hatched.

    path, a list of states, is drawn as arrows; with totals, each cell it reaches shows the
    running sum of rewards (-1 a step, -100 for a step into the cliff, which returns to S: the
    step after a cliff cell starts from S). label: name the cliff on the grid.
    """
    ax = _axes(ax, (11, 4.2))
    for state in range(ROWS * COLS):
        col, row = _cell(state)
        cliff = state in CLIFF
        face = (OKABE_ITO["vermillion"] if cliff else OKABE_ITO["green"] if state == GOAL
                else OKABE_ITO["sky"] if state == START else "white")
        ax.add_patch(Rectangle((col - 0.5, row - 0.5), 1, 1, facecolor=face, alpha=0.55 if cliff else 0.8,
                               edgecolor="grey", hatch="///" if cliff else None, lw=0.8))
        if numbers:
            ax.text(col - 0.42, row - 0.3, str(state), fontsize=8, color="black", clip_on=True)
    for state, name in ((START, "S"), (GOAL, "G")):
        ax.text(*_cell(state), name, ha="center", va="center", fontsize=13, weight="bold", clip_on=True)
    if label:
        ax.text(5.5, 3.05, "cliff: -100, back to S", ha="center", va="center", fontsize=10,
                bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.9})
    if path is not None:
        total = 0
        for a, b in zip(path[:-1], path[1:]):
            fell = b in CLIFF
            total += -100 if fell else -1
            _arrow(ax, _cell(START if a in CLIFF else a), _cell(b), color=OKABE_ITO["blue"])
            if fell:
                _arrow(ax, _cell(b), _cell(START), color=OKABE_ITO["vermillion"], dashed=True, rad=0.4)
            if totals:
                col, row = _cell(START if fell else b)
                ax.text(col + 0.1, row + 0.3, f"{total}", fontsize=8.5, color=OKABE_ITO["blue"],
                        weight="bold")
    ax.set(xlim=(-0.5, COLS - 0.5), ylim=(ROWS - 0.5, -0.5), xticks=range(COLS), yticks=range(ROWS),
           xlabel="column", ylabel="row", title=title, aspect="equal")
    return ax


STEP_KINDS = (
    ("a move: -1", (25, 26), "right from 25 to 26", (0, 4)),
    ("a wall: -1, same cell", (36, 36), "left from 36: stays on 36", (0, 4)),
    ("a fall: -100, back to S", (36, 37), "right from 36 into the cliff", (0, 4)),
    ("the goal: -1, terminated", (35, 47), "down from 35: the episode ends", (7, 11)),
)
"""(title, (from, to), what happens, the columns shown) of each kind of step."""


def step_kinds(fig: Figure | None = None) -> Figure:
    """Four panels, one per kind of step on the cliff: a move, a wall bump, a fall and the goal."""
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(10, 6), layout="constrained")
    axes = fig.subplots(2, 2)
    for ax, (title, (a, b), note, (first, last)) in zip(axes.flat, STEP_KINDS):
        cliff_grid(ax, title=f"{title}\n({note})", label=False)
        col, row = _cell(a)
        if a == b:  # against the wall and back: the same cell, one step spent
            ax.plot([col - 0.5, col - 0.5], [row - 0.5, row + 0.5], color="black", lw=5)
            _arrow(ax, (col, row - 0.2), (col - 0.45, row - 0.2), color=OKABE_ITO["blue"])
            _arrow(ax, (col - 0.45, row + 0.2), (col, row + 0.2), color=OKABE_ITO["blue"])
        else:
            _arrow(ax, _cell(a), _cell(b), color=OKABE_ITO["blue"])
            if b in CLIFF:
                _arrow(ax, _cell(b), _cell(START), color=OKABE_ITO["vermillion"], dashed=True, rad=0.6)
        ax.set(xlim=(first - 0.5, last + 0.5), ylim=(3.5, 0.5), xticks=range(first, last + 1),
               yticks=range(1, 4), xlabel="column", ylabel="row")
    return fig


def episode_timelines(ax: Axes | None = None, ended_at: int = 13, cut_at: int = 99) -> Axes:
    """Two episodes as rows of steps: one the goal ends (terminated), one the step cap cuts (truncated)."""
    ax = _axes(ax, (10, 2.6))
    for y, n, color, note in ((1, ended_at, OKABE_ITO["green"], f"terminated at step {ended_at}: "
                               "the goal ends the episode, nothing comes after"),
                              (0, cut_at, OKABE_ITO["orange"], f"truncated at step {cut_at}: "
                               "max_steps cuts it, the world would go on")):
        ax.barh(y, n, color=color, edgecolor="black", height=0.5)
        ax.text(n + 1, y, note, va="center", fontsize=9.5)
    ax.set(yticks=[0, 1], yticklabels=["wandering episode", "best route"], xlim=(0, 230),
           xlabel="steps taken", title="Two ways an episode stops")
    return ax


# --- chapter 3: epsilon-greedy ------------------------------------------------------------------


def epsilon_greedy_tree(ax: Axes | None = None, epsilon: float = 0.2, n_actions: int = 4,
                        names: Sequence[str] = ("up", "right", "down", "left"), greedy: int = 0) -> Axes:
    """Epsilon-greedy as a tree: a coin says explore (epsilon) or exploit; each leaf with its chance."""
    epsilon = check_range("epsilon", epsilon, 0, 1)
    if len(names) != n_actions or not 0 <= greedy < n_actions:
        raise QLearnError(f"names must name the {n_actions} actions and greedy be one of them")
    ax = _axes(ax, (9, 4))
    root, explore, exploit = (0.08, 0.5), (0.42, 0.75), (0.42, 0.22)
    ax.text(*root, "state s", ha="center", va="center", fontsize=11,
            bbox={"boxstyle": "circle", "facecolor": "white"})
    _arrow(ax, root, explore, f"explore\n$\\varepsilon$ = {epsilon:g}", offset=(-0.03, 0.06))
    _arrow(ax, root, exploit, f"exploit\n$1 - \\varepsilon$ = {1 - epsilon:g}", offset=(-0.03, -0.07))
    ax.text(*explore, "random action", ha="center", va="center", fontsize=10,
            bbox={"boxstyle": "round", "facecolor": OKABE_ITO["orange"]})
    ax.text(*exploit, "argmax Q(s, a)", ha="center", va="center", fontsize=10,
            bbox={"boxstyle": "round", "facecolor": OKABE_ITO["sky"]})
    for i, name in enumerate(names):
        y = 0.98 - i * 0.11
        _arrow(ax, (explore[0] + 0.07, explore[1]), (0.7, y))
        ax.text(0.72, y, f"{name}: $\\varepsilon / {n_actions}$ = {epsilon / n_actions:g}", va="center",
                fontsize=9.5)
    _arrow(ax, (exploit[0] + 0.08, exploit[1]), (0.7, exploit[1]))
    ax.text(0.72, exploit[1], f"{names[greedy]} (the best)", va="center", fontsize=9.5)
    total = 1 - epsilon + epsilon / n_actions
    ax.text(0.5, 0.02, f"{names[greedy]} in all: $1 - \\varepsilon + \\varepsilon/{n_actions}$ = "
            f"{total:g};   each other action: {epsilon / n_actions:g}", ha="center", fontsize=10.5,
            weight="bold")
    ax.set(xlim=(0, 1), ylim=(-0.05, 1.05), title=f"Epsilon-greedy with $\\varepsilon$ = {epsilon:g}: "
           "one coin, then an action")
    ax.axis("off")
    return ax


# --- chapter 4: backup diagrams ------------------------------------------------------------------


def _state(ax, x, y):
    ax.add_patch(Circle((x, y), 0.045, facecolor="white", edgecolor="black", lw=1.6, zorder=3))


def _action(ax, x, y):
    ax.add_patch(Circle((x, y), 0.022, facecolor="black", zorder=3))


def _terminal(ax, x, y):
    ax.add_patch(Rectangle((x - 0.04, y - 0.04), 0.08, 0.08, facecolor="grey", edgecolor="black", zorder=3))


def _line(ax, a, b):
    ax.plot(*zip(a, b), color="black", lw=1.3, zorder=1)


BACKUPS = {
    "Monte Carlo": ("V(s)", "G = r + γ r' + γ² r'' + ...\n(the whole episode)"),
    "TD(0)": ("V(s)", "r + γ V(s')\n(0 for V(s') if terminated)"),
    "SARSA": ("Q(s, a)", "r + γ Q(s', a')\na' the action taken next"),
    "Expected SARSA": ("Q(s, a)", "r + γ Σ π(a'|s') Q(s', a')\nthe policy's average"),
    "Q-learning": ("Q(s, a)", "r + γ max Q(s', a')\nthe best next action"),
}
"""Each method's backup: what it updates and its target, as the code computes it."""


def backup_diagrams(fig: Figure | None = None) -> Figure:
    """Sutton & Barto's backup diagrams of MC, TD(0), SARSA, Expected SARSA and Q-learning, side by side.

    Each shows what one update looks at, from the value updated (top) down to what its target
    reads; its target is written below it.
    """
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(13, 5.2), layout="constrained")
    axes = fig.subplots(1, len(BACKUPS))
    for ax, (name, (updated, target)) in zip(axes, BACKUPS.items()):
        x = 0.5
        if name == "Monte Carlo":
            ys = np.linspace(0.92, 0.3, 7)
            for i, y in enumerate(ys[:-1]):
                _line(ax, (x, y), (x, ys[i + 1]))
                (_state if i % 2 == 0 else _action)(ax, x, y)
            ax.text(x + 0.08, ys[-2], "...", fontsize=14, va="center")
            _terminal(ax, x, ys[-1])
        elif name == "TD(0)":
            _line(ax, (x, 0.9), (x, 0.72))
            _line(ax, (x, 0.72), (x, 0.52))
            _state(ax, x, 0.9)
            _action(ax, x, 0.72)
            _state(ax, x, 0.52)
        else:
            _line(ax, (x, 0.9), (x, 0.7))
            _action(ax, x, 0.9)
            _state(ax, x, 0.7)
            leaves = [x] if name == "SARSA" else [0.25, 0.42, 0.58, 0.75]
            for leaf in leaves:
                _line(ax, (x, 0.7), (leaf, 0.5))
                _action(ax, leaf, 0.5)
            if name == "Q-learning":  # the arc across the branches: take the max
                arc = np.linspace(-0.55, 0.55, 30)
                ax.plot(x + 0.2 * np.sin(arc), 0.7 - 0.13 * np.cos(arc), color=OKABE_ITO["vermillion"],
                        lw=2)
                ax.text(x, 0.42, "max", ha="center", color=OKABE_ITO["vermillion"], fontsize=10)
        ax.text(x, 1.0, f"updates {updated}", ha="center", fontsize=10)
        ax.text(x, 0.12, f"target:\n{target}", ha="center", va="center", fontsize=9.5,
                bbox={"boxstyle": "round", "facecolor": OKABE_ITO["yellow"], "alpha": 0.35})
        ax.set(xlim=(0, 1), ylim=(0, 1.05), title=name, aspect="equal")
        ax.axis("off")
    fig.suptitle("Backup diagrams: ○ a state, ● an action, ■ the end of an episode; "
                 "each update reads what hangs below it")
    return fig
