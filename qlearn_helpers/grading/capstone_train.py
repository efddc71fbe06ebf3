"""The capstone's training: train_many's runs, one by one, in a loop written for speed.

It draws the same random numbers in the same order as train_many's plain-Python path, so for
the same seed it learns the same tables (tests/test_capstone.py holds them equal). It is about
three times faster: the update rules of tabular.py and the epsilon-greedy choice are written out
inside the loop instead of called at every step, which a check that trains five runs needs.
"""

from __future__ import annotations

from bisect import bisect_right

import numpy as np

from ..algorithms import check_algorithm, coin_generator
from ..config import Config
from ..course.many_runs import ManyResult
from ..errors import QLearnError
from ..transitions import Transitions

BLOCK = 4096
"""Uniform draws made at a time: train_many's block, so the two read the same stream."""
KINDS = {"q_learning": 0, "sarsa": 1, "expected_sarsa": 2, "double_q_learning": 3}


class _Stream:
    """train_many's uniform draws as one list: it pops each block of BLOCK draws from its end."""

    def __init__(self, seed):
        self.rng, self.values, self.used = np.random.default_rng(seed), [], 0

    def ensure(self, n):
        """Make at least n more draws available from self.used on."""
        if len(self.values) - self.used < n:
            self.values, self.used = self.values[self.used:], 0
            while len(self.values) < n + 8 * BLOCK:  # a few blocks at a time: slicing costs too
                self.values.extend(self.rng.random(BLOCK)[::-1].tolist())


def train_runs(transitions: Transitions, config: Config, n_runs: int, algorithm: str,
               seed: int) -> ManyResult:
    """n_runs independent runs of algorithm with config on a world's model: train_many's, faster."""
    check_algorithm(algorithm)
    if transitions.reward_std.any() or (transitions.available_actions != transitions.n_actions).any():
        raise QLearnError("train_runs takes worlds with plain rewards and every action in every state")
    stream = _Stream(seed)
    shape = (transitions.n_states, transitions.n_actions)
    tables = np.zeros((2 if algorithm == "double_q_learning" else 1, n_runs, *shape))
    returns = np.zeros((n_runs, config.n_training_episodes))
    lengths = np.zeros((n_runs, config.n_training_episodes), dtype=np.int64)
    epsilons = (config.min_epsilon + (config.max_epsilon - config.min_epsilon) * np.exp(
        -config.decay_rate * np.arange(config.n_training_episodes))).tolist()
    for run in range(n_runs):
        learned, returns[run], lengths[run] = _one_run(transitions, config, KINDS[algorithm], epsilons,
                                                       stream, coin_generator(seed, run))
        tables[:, run] = learned
    Qtables = tables.mean(axis=0) if len(tables) == 2 else tables[0]
    return ManyResult(Qtables, returns, lengths, algorithm, tables)


def _model(transitions):
    """Per state and action: the outcomes' cumulative probabilities and their (next state, reward, end).

    The last cumulative probability is raised to 2, above any draw: train_many clips a draw at or
    above a sum that rounding left just below 1 to the last outcome, and so does this.
    """
    cum_prob = np.cumsum(transitions.prob, axis=2)
    cum_prob[:, :, -1] = 2.0
    outcomes = np.stack([transitions.next_state, transitions.reward, transitions.terminated], axis=-1)
    return [[(cum_prob[s, a].tolist(), [(int(s2), float(r), bool(end)) for s2, r, end in outcomes[s, a]])
             for a in range(transitions.n_actions)] for s in range(transitions.n_states)]


def _one_run(transitions, config, kind, epsilons, stream, coins):
    """One run's tables, returns and lengths: train_many's loop, each rule written out in it."""
    model, cum_start = _model(transitions), np.cumsum(transitions.start).tolist()
    several, last_state = transitions.prob.shape[2] > 1, transitions.n_states - 1
    n_actions, lr, gamma = transitions.n_actions, config.learning_rate, config.discount_factor
    steps = range(1, config.max_steps + 1)
    per_episode = 3 + 3 * config.max_steps  # the most draws an episode can make
    Q = np.full((transitions.n_states, n_actions), config.initial_value).tolist()
    other = [row[:] for row in Q] if kind == 3 else None
    policy = [[2 * v for v in row] for row in Q] if kind == 3 else Q  # Double Q acts on the sum
    heads, learns_first = [], kind in (0, 2)
    returns, lengths = [], []
    for eps in epsilons:
        stream.ensure(per_episode)
        u, i = stream.values, stream.used  # u[i] is the next draw
        state = min(bisect_right(cum_start, u[i]), last_state)
        if u[i + 1] < eps:
            action, i = int(u[i + 2] * n_actions), i + 3
        else:
            row = policy[state]
            action, i = row.index(max(row)), i + 2
        total = 0.0
        for step in steps:  # noqa: B007 (its last value is the episode's length)
            cum, outcomes = model[state][action]
            if several:
                s2, r, done = outcomes[bisect_right(cum, u[i])]
                i += 1
            else:
                s2, r, done = outcomes[0]
            if learns_first:  # Q-learning and Expected SARSA learn, then choose from the values now
                row = Q[s2]
                best = max(row)
                if done:
                    future = 0.0
                elif kind == 0:
                    future = best
                else:  # Expected SARSA: the epsilon-greedy average of the next state's values
                    future = eps / len(row) * sum(row) + (1 - eps) * best
                here = Q[state]
                here[action] += lr * (r + gamma * future - here[action])
                if u[i] < eps:
                    new_action, i = int(u[i + 1] * n_actions), i + 2
                else:
                    if s2 == state:  # the update changed this very row
                        best = max(row)
                    new_action, i = row.index(best), i + 1
            elif kind == 1:  # SARSA values the action it takes next, so it chooses that action first
                if u[i] < eps:
                    new_action, i = int(u[i + 1] * n_actions), i + 2
                else:
                    row = Q[s2]
                    new_action, i = row.index(max(row)), i + 1
                future = 0.0 if done else Q[s2][new_action]
                Q[state][action] += lr * (r + gamma * future - Q[state][action])
            else:  # Double Q-learning: a coin picks the table that learns; the other values
                if not heads:
                    heads = (coins.random(BLOCK) < 0.5).tolist()[::-1]
                a_table, b_table = (other, Q) if heads.pop() else (Q, other)
                row = a_table[s2]
                future = 0.0 if done else b_table[s2][row.index(max(row))]
                a_table[state][action] += lr * (r + gamma * future - a_table[state][action])
                policy[state][action] = Q[state][action] + other[state][action]
                if u[i] < eps:  # then it chooses from the values as they are now
                    new_action, i = int(u[i + 1] * n_actions), i + 2
                else:
                    row = policy[s2]
                    new_action, i = row.index(max(row)), i + 1
            total += r
            state, action = s2, new_action
            if done:
                break
        stream.used = i
        returns.append(total)
        lengths.append(step)
    return (Q,) if kind != 3 else (Q, other), returns, lengths
