"""The Q-table, the policies read from it and the update rules that write it: the agent itself.

These are the functions the exercises ask for, written the way the lessons' boxes write them.
They run at every step of training, so they check nothing: `train`, `evaluate_agent` and
`Config` check their inputs once, before the first step. Rows are read as Qtable[state] and
cells as Qtable[state][action], as the article writes them, so lists of lists work too.

Every update rule moves one cell a fraction `learning_rate` of the way to a target,

    Q[s, a] <- Q[s, a] + learning_rate * (target - Q[s, a]),    target = r + gamma * future,

returns the TD error target - Q[s, a], and differs from the others only in `future`, the
value of the next state s' (0 after a terminal step: there is no next state).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .config import MAX_CELLS
from .errors import QLearnError, check_range

if TYPE_CHECKING:
    from gymnasium import spaces


def initialize_q_table(state_space: spaces.Discrete | int, action_space: spaces.Discrete | int,
                       initial_value: float = 0.0) -> np.ndarray:
    """A table of initial_value (the article: zeros), one row per state and one column per action."""
    shape = tuple(check_range(name, getattr(space, "n", space), 1, MAX_CELLS, integer=True)
                  for name, space in (("state_space", state_space), ("action_space", action_space)))
    if shape[0] * shape[1] > MAX_CELLS:
        raise QLearnError(f"a Q-table may hold at most {MAX_CELLS:,} cells, got {shape[0]:,} states "
                          f"x {shape[1]:,} actions")
    return np.full(shape, check_range("initial_value", initial_value, -1e6, 1e6))


def greedy_action(Qtable: np.ndarray, state: int) -> int:
    """The action with the highest value in this state (the lowest one on ties)."""
    return int(np.argmax(Qtable[state]))


def epsilon_greedy(Qtable: np.ndarray, state: int, epsilon: float, rng: np.random.Generator) -> int:
    """A uniformly random action with probability epsilon, else the greedy one."""
    if rng.random() < epsilon:
        return int(rng.integers(len(Qtable[state])))
    return greedy_action(Qtable, state)


def decay_epsilon(episode: int, min_epsilon: float, max_epsilon: float, decay_rate: float) -> float:
    """Epsilon for this episode: max_epsilon at episode 0, falling exponentially towards min_epsilon."""
    return min_epsilon + (max_epsilon - min_epsilon) * math.exp(-decay_rate * episode)


def q_learning_update(Qtable: np.ndarray, state: int, action: int, reward: float, new_state: int,
                      terminated: bool, learning_rate: float, discount_factor: float) -> float:
    """Q-learning: the future is the best value of the next state, whatever the agent does next."""
    future = 0.0 if terminated else max(Qtable[new_state])
    td_error = float(reward + discount_factor * future - Qtable[state][action])
    Qtable[state][action] += learning_rate * td_error
    return td_error


def sarsa_update(Qtable: np.ndarray, state: int, action: int, reward: float, new_state: int, new_action: int,
                 terminated: bool, learning_rate: float, discount_factor: float) -> float:
    """SARSA: the future is the value of the action the agent will really take next, new_action."""
    future = 0.0 if terminated else Qtable[new_state][new_action]
    td_error = float(reward + discount_factor * future - Qtable[state][action])
    Qtable[state][action] += learning_rate * td_error
    return td_error


def expected_sarsa_update(Qtable: np.ndarray, state: int, action: int, reward: float, new_state: int,
                          terminated: bool, learning_rate: float, discount_factor: float,
                          epsilon: float) -> float:
    """Expected SARSA: the future is the average value of the next state under epsilon-greedy."""
    row = Qtable[new_state]
    # each action has probability epsilon / n; the greedy one also gets the remaining 1 - epsilon
    future = 0.0 if terminated else epsilon / len(row) * sum(row) + (1 - epsilon) * max(row)
    td_error = float(reward + discount_factor * future - Qtable[state][action])
    Qtable[state][action] += learning_rate * td_error
    return td_error


def double_q_learning_update(Qtable_a: np.ndarray, Qtable_b: np.ndarray, state: int, action: int,
                             reward: float, new_state: int, terminated: bool, learning_rate: float,
                             discount_factor: float) -> float:
    """Double Q-learning: table A picks the best next action, table B says what it is worth.

    Only Qtable_a[state][action] changes. Valuing A's choice with B's independent estimate
    removes the upward bias of a max over noisy values (Sutton & Barto, 2nd ed., 2018,
    section 6.7). The caller flips a fair coin at every step to decide which table plays A.
    """
    row = Qtable_a[new_state]
    best = max(range(len(row)), key=row.__getitem__)  # argmax; ties go to the lowest action
    future = 0.0 if terminated else Qtable_b[new_state][best]
    td_error = float(reward + discount_factor * future - Qtable_a[state][action])
    Qtable_a[state][action] += learning_rate * td_error
    return td_error
