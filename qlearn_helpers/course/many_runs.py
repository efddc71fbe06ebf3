"""train_many() and evaluate_many(): many independent runs at once, stepping through the transition table.

The semantics are train()'s, run by run: the same update rules (tabular.py, through algorithms.py),
epsilon per episode, `max_steps` truncation, no bootstrap after a terminal
transition, ties broken towards the lowest action (or at random, if asked).
Two ways to run them, with the same results for the same draws:

- **one by one**, in plain Python, for a few runs on a world with fixed rewards (numpy's
  per-call cost dominates there), ties to the lowest action: lists of lists, the rules
  written out in the loop;
- **in lockstep** with numpy for many: every run takes one step per iteration, each
  with its own episode counter, so a run that finishes early never waits for a slow one.
"""

from __future__ import annotations

import bisect
import time
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from ..algorithms import check_algorithm, coin_generator, column_max
from ..config import MAX_EVAL_EPISODES, MAX_EVAL_STEPS, MAX_SEED, MAX_STEPS, Config, check_eval_budget
from ..errors import QLearnError, check_q_table, check_range
from ..transitions import Transitions, transition_table
from ..worlds import make_env

FEW_RUNS = 48
"""Up to this many runs, train_many runs them one by one in plain Python (faster than numpy there).

Measured with benchmarks/benchmark.py (CPU time, 500 episodes on CliffWalking): the two ways
break even between 48 and 64 runs; one run alone is about 40 times faster one by one.
"""
TIES = ("lowest", "random")
MAX_BYTES = 2 * 10**9
"""Most memory train_many and evaluate_many may ask for: what a laptop can spare."""
MAX_MANY_EVAL_STEPS = 100 * MAX_EVAL_STEPS
"""Most steps of all of evaluate_many's episodes together: about a minute when every episode loops."""


def _check_memory(what, n_bytes, formula):
    if n_bytes > MAX_BYTES:
        raise QLearnError(f"{what} would need about {n_bytes / 1e9:,.1f} GB ({formula}), more than "
                          f"the {MAX_BYTES / 1e9:g} GB allowed: use fewer runs or episodes")


@dataclass
class ManyResult:
    """What train_many() learned: one row per run."""

    Qtables: np.ndarray
    """Learned tables, runs x states x actions: what each run's greedy policy reads."""
    episode_returns: np.ndarray
    """Sum of rewards, runs x episodes."""
    episode_lengths: np.ndarray
    """Steps, runs x episodes."""
    algorithm: str = "q_learning"
    tables: np.ndarray | None = None
    """Every table learned, tables x runs x states x actions (Double Q-learning: 2; Qtables is their mean)."""


BLOCK = 4096
"""Uniform draws made at a time (scalar calls to a numpy Generator are slow)."""


class _Stream:
    """A run's uniform draws as one list, topped up a few blocks at a time (slicing costs too)."""

    def __init__(self, rng):
        self.rng, self.values, self.used = rng, [], 0

    def ensure(self, n):
        """Make at least n more draws available from self.used on."""
        if len(self.values) - self.used < n:
            self.values, self.used = self.values[self.used:], 0
            while len(self.values) < n + 8 * BLOCK:
                self.values.extend(self.rng.random(BLOCK)[::-1].tolist())


def _model(transitions):
    """Per state and action: the outcomes' cumulative probabilities and their (next state, reward, end).

    The last cumulative probability is raised to 2, above any draw: a draw at or above a sum that
    rounding left just below 1 goes to the last outcome, as in lockstep.
    """
    cum_prob = np.cumsum(transitions.prob, axis=2)
    cum_prob[:, :, -1] = 2.0
    outcomes = np.stack([transitions.next_state, transitions.reward, transitions.terminated], axis=-1)
    return [[(cum_prob[s, a].tolist(), [(int(s2), float(r), bool(end)) for s2, r, end in outcomes[s, a]])
             for a in range(transitions.n_actions)] for s in range(transitions.n_states)]


def _plain(transitions):
    """True for a world the one-by-one loop models: fixed rewards, every action offered everywhere."""
    return not transitions.reward_std.any() and bool((transitions.available_actions
                                                      == transitions.n_actions).all())


def _train_one_by_one(transitions, config, n_runs, alg, rng, seed, ties, epsilons, deadline=None):
    """train_many for a few runs on a plain world: each run alone, in plain Python, as train() runs it.

    Past deadline (a perf_counter time), the first run stops at the end of its episode, and the
    others train as many episodes as it did.
    """
    stream, epsilons = _Stream(rng), epsilons.tolist()
    shape = (transitions.n_states, transitions.n_actions)
    all_tables = np.zeros((alg.n_tables, n_runs, *shape))
    returns = np.zeros((n_runs, config.n_training_episodes))
    lengths = np.zeros((n_runs, config.n_training_episodes), dtype=np.int64)
    for run in range(n_runs):
        tables, run_returns, run_lengths = _one_run(transitions, config, alg, epsilons, stream,
                                                    coin_generator(seed, run), deadline if run == 0 else None)
        epsilons = epsilons[:len(run_returns)]  # the first run may have stopped early
        all_tables[:, run] = tables
        returns[run, :len(run_returns)], lengths[run, :len(run_lengths)] = run_returns, run_lengths
    return all_tables, returns[:, :len(epsilons)], lengths[:, :len(epsilons)]


def _one_run(transitions, config, alg, epsilons, stream, coins, deadline):
    """One run's tables, returns and lengths, the update rules of tabular.py written out in the loop.

    Calling the rules at every step costs three times as much (a capstone check trains five runs);
    tests hold this loop to train()'s results exactly, and to the rules' targets.
    """
    model, cum_start = _model(transitions), np.cumsum(transitions.start).tolist()
    several, last_state = transitions.prob.shape[2] > 1, transitions.n_states - 1
    n_actions, lr, gamma = transitions.n_actions, config.learning_rate, config.discount_factor
    steps = range(1, config.max_steps + 1)
    per_episode = 3 + 3 * config.max_steps  # the most draws an episode can make
    double, expected = alg.n_tables == 2, "epsilon" in alg.reads
    Q = np.full((transitions.n_states, n_actions), config.initial_value).tolist()
    other = [row[:] for row in Q] if double else None
    policy = [[2 * v for v in row] for row in Q] if double else Q  # Double Q acts on the sum
    heads, returns, lengths = [], [], []
    for eps in epsilons:
        stream.ensure(per_episode)
        u, i = stream.values, stream.used  # u[i] is the next draw
        state = min(bisect.bisect_right(cum_start, u[i]), last_state)
        if u[i + 1] < eps:
            action, i = int(u[i + 2] * n_actions), i + 3
        else:
            row = policy[state]
            action, i = row.index(max(row)), i + 2
        total = 0.0
        for step in steps:  # noqa: B007 (its last value is the episode's length)
            cum, outcomes = model[state][action]
            if several:
                s2, r, done = outcomes[bisect.bisect_right(cum, u[i])]
                i += 1
            else:
                s2, r, done = outcomes[0]
            if alg.on_policy:  # SARSA values the action it takes next, so it chooses that action first
                if u[i] < eps:
                    new_action, i = int(u[i + 1] * n_actions), i + 2
                else:
                    row = Q[s2]
                    new_action, i = row.index(max(row)), i + 1
                future = 0.0 if done else Q[s2][new_action]
                Q[state][action] += lr * (r + gamma * future - Q[state][action])
            else:
                if double:  # a coin picks the table that learns; the other values its choice
                    if not heads:
                        heads = (coins.random(BLOCK) < 0.5).tolist()[::-1]
                    learning, valuing = (other, Q) if heads.pop() else (Q, other)
                    row = learning[s2]
                    future = 0.0 if done else valuing[s2][row.index(max(row))]
                    learning[state][action] += lr * (r + gamma * future - learning[state][action])
                    policy[state][action] = Q[state][action] + other[state][action]
                else:  # Q-learning, or Expected SARSA's epsilon-greedy average of the next values
                    row = Q[s2]
                    best = max(row)
                    average = eps / n_actions * sum(row) + (1 - eps) * best if expected else best
                    Q[state][action] += lr * (r + gamma * (0.0 if done else average) - Q[state][action])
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
        if deadline is not None and time.perf_counter() > deadline:
            break
    return ((Q, other) if double else (Q,)), returns, lengths


class _LockstepCoins:
    """Double Q-learning's coins of many runs: run r draws coin_generator(seed, r) as train() does.

    Every live run takes one step per lockstep iteration, so all of them are at the same
    draw of their own coin stream: one column of a block of draws serves them all.
    """

    def __init__(self, seed, n_runs, block=4096):
        self.generators = [coin_generator(seed, run) for run in range(n_runs)]
        self.block, self.t = max(16, min(block, 4_000_000 // n_runs)), 0
        self.heads = None

    def next(self, live):
        if self.t % self.block == 0:
            self.heads = np.array([g.random(self.block) < 0.5 for g in self.generators])
        column = self.heads[:, self.t % self.block]
        self.t += 1
        return column[live]


class _Lockstep:
    """The transition table flattened for fast lookups, and the random draws of many runs at once."""

    def __init__(self, transitions, rng, ties):
        self.rng, self.n_actions, self.n_outcomes = rng, transitions.n_actions, transitions.prob.shape[2]
        self.next_state = transitions.next_state.reshape(-1)  # index (s * n_actions + a) * n_outcomes + k
        self.mean_reward = transitions.reward.reshape(-1)
        self.reward_std = transitions.reward_std.reshape(-1) if transitions.reward_std.any() else None
        self.terminated = transitions.terminated.reshape(-1)
        self.cum_prob = np.cumsum(transitions.prob, axis=2).reshape(-1, self.n_outcomes)
        self.cum_start = np.cumsum(transitions.start)
        certain_start = np.isclose(transitions.start.max(), 1)
        self.single_start = int(np.argmax(transitions.start)) if certain_start else None
        offered = transitions.available_actions
        self.offered = None if np.all(offered == self.n_actions) else offered
        self.unoffered = None if self.offered is None else np.arange(self.n_actions) >= offered[:, None]
        self.random_ties = ties == "random"

    def actions(self, rows, epsilon, states):
        """Epsilon-greedy over each row of Q values (changed in place), among the actions its state offers."""
        u = self.rng.random((3 if self.random_ties else 2, len(rows)))
        k = self.n_actions if self.offered is None else self.offered[states]
        random_actions = (u[1] * k).astype(np.int64)
        if self.offered is not None:
            masked = np.flatnonzero(k < self.n_actions)
            rows[masked] = np.where(self.unoffered[states[masked]], -np.inf, rows[masked])
        greedy = rows.argmax(axis=1)
        if self.random_ties:
            best = rows == column_max(rows)[:, None]
            ties = np.flatnonzero(np.count_nonzero(best, axis=1) > 1)
            if ties.size:  # pick the nth of the tied maxima, n uniform
                nth = (u[2, ties] * np.count_nonzero(best[ties], axis=1)).astype(np.int64)
                greedy[ties] = (best[ties].cumsum(axis=1) > nth[:, None]).argmax(axis=1)
        return np.where(u[0] < epsilon, random_actions, greedy)

    def starts(self, n):
        if self.single_start is not None:
            return np.full(n, self.single_start)
        return np.minimum(np.searchsorted(self.cum_start, self.rng.random(n), side="right"),
                          len(self.cum_start) - 1)

    def outcomes(self, states, actions):
        """Flat index of a sampled outcome of each (state, action)."""
        sa = states * self.n_actions + actions
        if self.n_outcomes == 1:
            return sa
        u = self.rng.random(len(sa))[:, None]
        k = np.minimum((u >= self.cum_prob[sa]).sum(axis=1), self.n_outcomes - 1)
        return sa * self.n_outcomes + k

    def rewards(self, out):
        """The reward of each sampled outcome: its mean, plus noise where the world has some."""
        if self.reward_std is None:
            return self.mean_reward[out]
        return self.mean_reward[out] + self.reward_std[out] * self.rng.standard_normal(len(out))


def _train_in_lockstep(transitions, config, n_runs, alg, rng, seed, ties, epsilons, deadline=None):
    """train_many for many runs: every table in one array, one numpy step per iteration for all runs.

    Past deadline (a perf_counter time), every run stops once it has as many episodes as the
    furthest run will have at the end of its episode.
    """
    m = _Lockstep(transitions, rng, ties)
    n_states, n_actions, n_episodes = transitions.n_states, transitions.n_actions, config.n_training_episodes
    lr, gamma, size = config.learning_rate, config.discount_factor, n_runs * n_states
    # Row k * size + r * n_states + s holds table k's values of run r in state s.
    Q = np.full((alg.n_tables * size, n_actions), config.initial_value)
    Qflat = Q.reshape(-1)

    def acting(rows):
        """The values the policy reads: the table, or Double Q-learning's sum of the two."""
        return np.take(Q, rows, axis=0) if alg.n_tables == 1 else Q[rows] + Q[rows + size]

    offset = np.arange(n_runs) * n_states
    coins = _LockstepCoins(seed, n_runs) if alg.n_tables == 2 else None
    returns = np.zeros((n_runs, n_episodes))
    lengths = np.zeros((n_runs, n_episodes), dtype=np.int64)
    episode = np.zeros(n_runs, dtype=np.int64)
    steps = np.zeros(n_runs, dtype=np.int64)
    total = np.zeros(n_runs)
    state = m.starts(n_runs)
    action = m.actions(acting(offset + state), epsilons[0], state)  # read by on-policy algorithms only
    live = slice(None)  # all runs, until some finish their episodes

    while True:
        s, eps, rows = state[live], epsilons[episode[live]], offset[live]
        # SARSA acts as its last target assumed; the others choose from the values as they are now.
        a = action[live] if alg.on_policy else m.actions(acting(rows + s), eps, s)
        out = m.outcomes(s, a)
        s2, r, term = m.next_state[out], m.rewards(out), m.terminated[out]
        steps[live] += 1
        total[live] += r
        learning = other = rows
        if alg.n_tables == 2:  # as train(): heads (a draw below 0.5) swap the tables' roles
            heads = coins.next(live)
            learning, other = rows + np.where(heads, size, 0), rows + np.where(heads, 0, size)
        next_action = m.actions(acting(rows + s2), eps, s2) if alg.on_policy else None
        next_rows = np.take(Q, learning + s2, axis=0)
        other_rows = next_rows if alg.n_tables == 1 else np.take(Q, other + s2, axis=0)
        future = alg.future(next_rows, other_rows, next_action, eps)
        cell = (learning + s) * n_actions + a
        Qflat[cell] += lr * (r + gamma * np.where(term, 0.0, future) - Qflat[cell])
        state[live] = s2  # s and a may be views of state and action: not used after this
        if alg.on_policy:
            action[live] = next_action

        done = term | (steps[live] >= config.max_steps)
        if not done.any():
            continue
        ended = np.flatnonzero(done) if isinstance(live, slice) else live[done]
        returns[ended, episode[ended]] = total[ended]
        lengths[ended, episode[ended]] = steps[ended]
        episode[ended] += 1
        total[ended], steps[ended] = 0.0, 0
        state[ended] = m.starts(ended.size)
        if alg.on_policy:
            action[ended] = m.actions(acting(offset[ended] + state[ended]),
                                      epsilons[np.minimum(episode[ended], n_episodes - 1)], state[ended])
        cut = deadline is not None and n_episodes == len(epsilons) and time.perf_counter() > deadline
        if cut:
            # The furthest run ends the episode it is in; the others catch up with it, then stop.
            n_episodes = min(int(episode.max()) + 1, n_episodes)
        if cut or episode[ended].max() >= n_episodes:
            live = np.flatnonzero(episode < n_episodes)
            if not live.size:
                break
    Q = Q.reshape(alg.n_tables, n_runs, n_states, n_actions)
    return Q, returns[:, :n_episodes], lengths[:, :n_episodes]


def _world(env_id, env_kwargs) -> tuple[gym.Env, Transitions]:
    """The (closed) environment and its transition table."""
    env = make_env(env_id, **env_kwargs)
    env.close()
    return env, transition_table(env)


def train_many(env_id: str, config: Config, n_runs: int, algorithm: str = "q_learning",
               seed: int | None = None, *, ties: str = "lowest", seconds: float | None = None,
               **env_kwargs: object) -> ManyResult:
    """Train n_runs independent agents with config, all at once, from the world's transition table.

    Args:
        env_id: a registered id (make_env's rules); env_kwargs go to make_env, e.g. is_slippery=False.
        config: the hyperparameters of every run (config.env_id is not used: env_id is).
        n_runs: how many independent runs.
        algorithm: a name in ALGORITHMS.
        seed: seeds all runs together (default config.seed); the same seed gives the same result.
        ties: how the greedy choice breaks ties: "lowest" action, as train() does, or "random"
            (Sutton & Barto's figures).
        seconds: a time budget (the explorer's): once the runs' share of it has passed, training
            stops at an episode's end, every run with the same number of episodes, and the result
            holds only those (fewer columns than config.n_training_episodes). It is then exactly
            what training that many episodes gives. Default None: every episode.

    Returns:
        A ManyResult, one row per run.

    Example:
        >>> from qlearn_helpers import Config
        >>> from qlearn_helpers.course.many_runs import evaluate_many, train_many
        >>> many = train_many("CliffWalking-v1", Config(n_training_episodes=300), 20, seed=0)
        >>> many.Qtables.shape, many.episode_returns.shape
        ((20, 48, 4), (20, 300))
        >>> evaluate_many("CliffWalking-v1", many.Qtables, 1, 99).mean()
        np.float64(-13.0)
    """
    check_algorithm(algorithm)
    if not isinstance(config, Config):
        raise QLearnError(f"config must be a Config, e.g. Config(n_training_episodes=500), got {config!r}")
    _, transitions = _world(env_id, env_kwargs)
    return train_on(transitions, config, n_runs, algorithm, seed, ties=ties, seconds=seconds)


def train_on(transitions: Transitions, config: Config, n_runs: int, algorithm: str = "q_learning",
             seed: int | None = None, *, ties: str = "lowest", seconds: float | None = None) -> ManyResult:
    """train_many on a world's model given as a Transitions table (the capstone's pinned worlds)."""
    alg = check_algorithm(algorithm)
    if not isinstance(config, Config):
        raise QLearnError(f"config must be a Config, e.g. Config(n_training_episodes=500), got {config!r}")
    n_runs = check_range("n_runs", n_runs, 1, 10**7, integer=True)
    if ties not in TIES:
        raise QLearnError(f"ties must be one of {', '.join(TIES)}; got {ties!r}")
    seed = config.seed if seed is None else check_range("seed", seed, 0, MAX_SEED, integer=True)
    if seconds is not None:
        seconds = check_range("seconds", seconds, 0, 10**6, low_open=True)
    cells = transitions.n_states * transitions.n_actions
    _check_memory("train_many", n_runs * (16 * config.n_training_episodes + 8 * cells * (alg.n_tables + 1)),
                  f"n_runs x (16 bytes x n_training_episodes + 8 bytes x {cells} cells x "
                  f"{alg.n_tables + 1} tables) = {n_runs:,} x ({16 * config.n_training_episodes:,} + "
                  f"{8 * cells * (alg.n_tables + 1):,}) bytes")
    rng = np.random.default_rng(seed)
    epsilons = config.min_epsilon + (config.max_epsilon - config.min_epsilon) * np.exp(
        -config.decay_rate * np.arange(config.n_training_episodes))
    one_by_one = n_runs <= FEW_RUNS and ties == "lowest" and _plain(transitions)
    train_runs = _train_one_by_one if one_by_one else _train_in_lockstep
    # One by one, the first run decides how many episodes all runs train: it gets its share of the time.
    deadline = None if seconds is None else time.perf_counter() + seconds / (n_runs if one_by_one else 1)
    tables, returns, lengths = train_runs(transitions, config, n_runs, alg, rng, seed, ties, epsilons,
                                          deadline)
    return ManyResult(tables.mean(axis=0) if alg.n_tables > 1 else tables[0], returns, lengths,
                      algorithm, tables)


def evaluate_many(env_id: str, Qtables: np.ndarray, n_episodes: int, max_steps: int, seed: int = 0,
                  **env_kwargs: object) -> np.ndarray:
    """Greedy returns of each table over n_episodes episodes of at most max_steps steps.

    Args:
        env_id: a registered id; env_kwargs go to make_env.
        Qtables: one table (states x actions) or a stack of them (runs x states x actions).
        n_episodes: episodes per table (n_episodes x max_steps at most config.MAX_EVAL_STEPS,
            as in evaluate_agent; all tables together at most MAX_MANY_EVAL_STEPS).
        max_steps: step cap per episode.
        seed: seeds the world's randomness.

    Returns:
        An array runs x episodes of total rewards (one row for a single table).

    Example:
        >>> from qlearn_helpers import make_env
        >>> from qlearn_helpers.course.many_runs import evaluate_many
        >>> from qlearn_helpers.course.oracle import value_iteration
        >>> Q, _ = value_iteration(make_env("FrozenLake-v1"), 0.99)
        >>> wins = evaluate_many("FrozenLake-v1", Q, 10_000, 100, seed=0)
        >>> wins.shape, round(float(wins.mean()), 1)
        ((1, 10000), 0.7)
    """
    n_episodes = check_range("n_episodes", n_episodes, 1, MAX_EVAL_EPISODES, integer=True)
    max_steps = check_range("max_steps", max_steps, 1, MAX_STEPS, integer=True)
    check_eval_budget(n_episodes, max_steps, "n_episodes")
    seed = check_range("seed", seed, 0, MAX_SEED, integer=True)
    env, transitions = _world(env_id, env_kwargs)
    Qtables = np.asarray(Qtables) if isinstance(Qtables, (list, tuple)) else Qtables
    if getattr(Qtables, "ndim", 0) == 2:
        Qtables = Qtables[None]
    Qtables = check_q_table(Qtables, env, name="Qtables", stacked=True)
    n_runs = Qtables.shape[0]
    if n_runs * n_episodes * max_steps > MAX_MANY_EVAL_STEPS:
        raise QLearnError(
            f"runs x n_episodes x max_steps must be at most {MAX_MANY_EVAL_STEPS:,} (a greedy policy "
            f"that loops plays every step), got {n_runs:,} x {n_episodes:,} x {max_steps:,}")
    _check_memory("evaluate_many", 48 * n_runs * n_episodes,
                  f"48 bytes x runs x n_episodes = 48 x {n_runs:,} x {n_episodes:,}")
    m = _Lockstep(transitions, np.random.default_rng(seed), "lowest")
    n_states = transitions.n_states
    greedy = Qtables.argmax(axis=2).reshape(-1)  # run r, state s -> greedy[r * n_states + s]
    agents = np.repeat(np.arange(n_runs), n_episodes) * n_states  # every (run, episode) at once
    state = m.starts(agents.size)
    totals = np.zeros(agents.size)
    live = np.arange(agents.size)
    for _ in range(max_steps):
        s = state[live]
        out = m.outcomes(s, greedy[agents[live] + s])
        totals[live] += m.rewards(out)
        state[live] = m.next_state[out]
        live = live[~m.terminated[out]]
        if not live.size:
            break
    return totals.reshape(n_runs, n_episodes)
