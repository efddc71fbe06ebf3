"""Checkers of the two loops a learner writes, evaluate_agent and train: watched while they run.

The learner's loop gets a `WatchedEnv` (every reset and step logged; stopped when it runs past
max_steps or an episode's end) and, for training, a `ProbeRng` (every coin and draw logged).
From the log the checker replays what Q-learning makes of the steps taken and reads off the
epsilon each action was chosen with, so it judges what the loop did, not only its outcome.
"""

from __future__ import annotations

import copy
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from gymnasium.wrappers import TimeLimit

from ..config import Config
from ..worlds import find_env_id, make_env
from . import mistakes
from .judging import (
    ExerciseError,
    _package_code,
    call,
    checker,
    close,
    evaluation,
    name_mistake,
    not_a_number,
    passed,
    real,
    refuse_the_package,
    show,
    tabular,
)
from .probes import (
    OFF_BY_ONE,
    ONE_RESET,
    GlobalRandomness,
    ProbeRng,
    WatchedEnv,
    decisions,
    explore_probabilities,
    explored,
    without_ties,
)

# --- what both loops must do -----------------------------------------------------------------


def _check_episodes(env, n_episodes, max_steps):
    """Raise ExerciseError unless the loop reset once per episode and stopped each one properly."""
    if env.stopped:  # the learner's code caught our Stop and went on
        raise ExerciseError(env.stopped)
    episodes = env.episodes
    if not sum(len(e.steps) for e in episodes):
        raise ExerciseError("your loop never called env.step on the env it was given: play the "
                            "env argument (the checker watches it)")
    if len(episodes) == 1 < n_episodes:
        raise ExerciseError(ONE_RESET.format(episodes=n_episodes))
    if len(episodes) != n_episodes:
        raise ExerciseError(f"play {n_episodes} episodes: env.reset() was called {len(episodes)} "
                            "times (once at the start of each episode)")
    long = next((i for i, e in enumerate(episodes) if len(e.steps) > max_steps), None)
    if long is not None:
        raise ExerciseError(OFF_BY_ONE.format(episode=long, steps=len(episodes[long].steps),
                                              max_steps=max_steps))
    if any(e.after_end for e in episodes):
        raise ExerciseError(env.no_break(final=True))
    for i, e in enumerate(episodes):
        if not e.ended and len(e.steps) < max_steps:
            raise ExerciseError(f"episode {i} stopped after {len(e.steps)} steps although it had "
                                f"not ended: run up to max_steps={max_steps} steps and stop only "
                                "when terminated or truncated")


def _stuck(env):
    """What a loop stopped by the time limit was doing, from what the env saw (for call's stuck)."""
    def why():
        if env.episodes and not env.episodes[-1].steps:
            return (" without calling env.step after its last env.reset(): does the step loop "
                    "call env.step(action)? (and stop when terminated or truncated)")
        return ""
    return why


def _greedy_mistake(steps, where):
    """The message for actions that were neither greedy nor random: [(Qtable, state, action, start)].

    where completes the fallback message: on which steps the action should have been greedy.
    """
    got = [a for _, _, a, _ in steps]
    want = [int(q[s].argmax()) for q, s, _, _ in steps]
    variants = [(m, [f(q, s) for q, s, _, _ in steps]) for m, f in mistakes.GREEDY]
    variants.append((mistakes.STALE_STATE, [int(q[start].argmax()) for q, _, _, start in steps]))
    message = name_mistake(got, want, variants, share=1.0)
    if message:
        return message
    q, s, a, _ = steps[0]
    return (f"in state {s} your loop took action {a}, but the greedy action is "
            f"{int(q[s].argmax())}: {where} act greedily, np.argmax(Qtable[state])")

# --- evaluate_agent ------------------------------------------------------------------------------


def _evaluation_cases(seed):
    """(what, env id, env options, max_steps, n_eval_episodes, Qtable, seed list), fully seeded."""
    rng = np.random.default_rng([seed, 6])
    safe = np.zeros((48, 4))
    safe[36, 0], safe[24:35, 1], safe[35, 2] = 1, 1, 1
    falls = np.zeros((48, 4))
    falls[36, 1] = 1
    stays = np.zeros((16, 4))
    stays[0, 0] = 1  # left at the start: against the wall, forever
    # The safe path again with a tie in every state on it, the lowest action the way on: a
    # random tie-break wanders, and in 1,300 steps even 5 % of exploring shows.
    ties = np.zeros((48, 4))
    ties[36, :2], ties[24:35, 1], ties[24:35, 3], ties[35, 2:] = 1, 1, 1, 1
    seeds = [int(s) for s in rng.integers(1000, size=100)]
    return [
        ("the 13-step path", "CliffWalking-v1", {}, 99, 3, safe, ()),
        ("a policy that walks into the cliff forever", "CliffWalking-v1", {}, 25, 2, falls, []),
        ("the slippery FrozenLake with 32 seeds for 30 episodes", "FrozenLake-v1", {}, 100, 30,
         rng.random((16, 4)), seeds[:32]),
        ("a policy that stays put on FrozenLake (its time limit is 100 steps)", "FrozenLake-v1",
         {"is_slippery": False}, 150, 2, stays, []),
        ("the slippery cliff with 20 seeds (a tuple)", "CliffWalkingSlippery-v1", {}, 40, 20,
         rng.normal(size=(48, 4)), tuple(seeds[30:50])),
        ("Taxi with 12 seeds for 10 episodes", find_env_id("Taxi"), {}, 30, 10,
         rng.normal(size=(500, 6)), seeds[:12]),
        ("100 episodes of the 13-step path, with two best actions in every state on it",
         "CliffWalking-v1", {}, 99, 100, ties, seeds),
    ]


def _check_reset_seeds(env, seeds):
    used = [e.seed for e in env.episodes]
    want = list(seeds)[:len(used)] or [None] * len(used)
    if used == want:
        return
    if not seeds:
        raise ExerciseError("with an empty seed list, reset without a seed: env.reset()")
    if all(s is None for s in used):
        raise ExerciseError("you ignored the seed list: reset each episode with "
                            "env.reset(seed=seed[episode])")
    if used[0] == seeds[0] and all(s is None for s in used[1:]):
        raise ExerciseError("only the first reset was seeded: reset every episode with "
                            "env.reset(seed=seed[episode])")
    if all(s == seeds[0] for s in used):
        raise ExerciseError("every episode was reset with seed[0]: use seed[episode]")
    if used == list(seeds[1:len(used) + 1]):
        raise ExerciseError("off by one: episode 0 is reset with seed[0], episode i with seed[i]")
    i = next(i for i, (u, w) in enumerate(zip(used, want)) if u != w)
    raise ExerciseError(f"episode {i} was reset with seed={used[i]!r}; it should be seed[{i}]={want[i]}")


def _pair(result: object) -> tuple[float, float]:
    """result as (mean, std), or ExerciseError saying why it is not a pair of numbers."""
    if isinstance(result, np.ndarray) and result.shape != (2,):
        raise ExerciseError(f"return a pair of numbers (mean_reward, std_reward); got an array of "
                            f"shape {result.shape}: return float(np.mean(rewards)), "
                            "float(np.std(rewards))")
    if not (isinstance(result, (tuple, list, np.ndarray)) and len(result) == 2):
        raise ExerciseError(f"return a pair (mean_reward, std_reward), got {result!r}")
    bad = next((x for x in result if real(x) is None), None)
    if bad is not None:
        raise ExerciseError(not_a_number(bad, "the mean and the standard deviation each")
                            + f", in {result!r}")
    return real(result[0]), real(result[1])


def _tie_broken(table, episodes):
    """(state, action) of the first step that took a best action other than np.argmax's, or None."""
    for e in episodes:
        for s, a, *_ in e.steps:
            if a != int(np.argmax(table[s])):
                return s, a
    return None


@checker
def check_evaluate_agent(fn: Callable, *, seed: int = 0) -> None:
    """evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed), watched on seven cases."""
    refuse_the_package(fn, "evaluate_agent")
    cases = _evaluation_cases(seed)
    got, want, plays, off = [], [], [], []
    for k, (_what, env_id, options, max_steps, n, table, seeds) in enumerate(cases):
        env = WatchedEnv(make_env(env_id, **options), max_steps, n, seed=seed * 100 + k)
        with GlobalRandomness() as randomness:  # the learner's copy of the seeds may be used up
            result = call(fn, env, max_steps, n, table.copy(), type(seeds)(seeds), stuck=_stuck(env))
        _check_episodes(env, n, max_steps)
        _check_reset_seeds(env, seeds)
        if any(event[0] == "sample" for event in env.log):
            raise ExerciseError("env.action_space.sample() takes a random action: when evaluating, "
                                "act greedily, np.argmax(Qtable[state])")
        off += [(table, s, a, e.start) for e in env.episodes for s, a, *_ in e.steps
                if a not in _greedy_set(table[s].tolist())]
        if not off and _tie_broken(table, env.episodes):
            s, a = _tie_broken(table, env.episodes)
            raise ExerciseError(f"in state {s} two actions tie for the best value and your code "
                                f"took {a}, not np.argmax's {int(np.argmax(table[s]))}: break ties "
                                "as np.argmax(Qtable[state]) does (the lowest action), so one table "
                                "always gets one score (a random tie-break has no seed here)")
        if randomness.used and not off:
            raise ExerciseError("your evaluate_agent drew from np.random (or Python's random): "
                                "evaluation acts greedily, np.argmax(Qtable[state]), with no "
                                "randomness of its own")
        got.append(_pair(result))
        episodes = [[step[2] for step in e.steps] for e in env.episodes]
        totals = [sum(e) for e in episodes]
        want.append((float(np.mean(totals)), float(np.std(totals))))
        plays.append((totals, [r for e in episodes for r in e], episodes))
    if off:
        raise ExerciseError(_greedy_mistake(off, "when evaluating, do not explore:"))
    if not all(close(g, w) for g, w in zip(got, want)):
        variants = [(m, [tuple(float(x) for x in f(*play)) for play in plays])
                    for m, f in mistakes.EVALUATION]
        message = name_mistake(got, want, variants)
        i = next(i for i, (g, w) in enumerate(zip(got, want)) if not close(g, w))
        (mean, got_mean), (std, got_std) = show(want[i][0], got[i][0]), show(want[i][1], got[i][1])
        raise ExerciseError(message or f"on {cases[i][0]} the episodes' totals have mean "
                            f"{mean} and standard deviation {std}; you returned ({got_mean}, "
                            f"{got_std}): return (np.mean(rewards), np.std(rewards))")
    for (what, env_id, options, max_steps, n, table, seeds), g in zip(cases, got):
        reference = evaluation.evaluate_agent(make_env(env_id, **options), max_steps, n, table, seeds)
        if not close(g, reference):  # every step was checked above: this should not happen
            raise ExerciseError(f"on {what} expected {reference}, got {g}")
    passed("evaluate_agent", f"watched on {len(cases)} cases: greedy steps, max_steps, break, "
           "one seed per reset, mean and standard deviation")

# --- train -------------------------------------------------------------------------------------


class _CliffEnds(gym.Wrapper):
    """CliffWalking where falling off the cliff also ends the episode (the agent is back at the start).

    The start's values are learned, so a terminal flag given wrongly changes them.
    """

    def step(self, action):
        state, reward, terminated, truncated, info = self.env.step(action)
        return state, reward, terminated or reward == -100, truncated, info


class _EndsAtTheLimit(gym.Wrapper):
    """On every third episode the step the time limit truncates also ends it (both flags True)."""

    def reset(self, **kwargs):
        self.episode = getattr(self, "episode", -1) + 1
        return self.env.reset(**kwargs)

    def step(self, action):
        state, reward, terminated, truncated, info = self.env.step(action)
        return state, reward, terminated or (truncated and self.episode % 3 == 0), truncated, info


def _probe(seed, kind):
    """A short training run the checker chooses: (env, config, label), every setting drawn from seed.

    "ends": the cliff ends the episode and a time limit below max_steps truncates it, so
    episodes end often and both ways, on some steps both at once. "cap": plain CliffWalking
    with a max_steps too short to reach the goal, so only the loop's own cap ends an episode.
    """
    rng = np.random.default_rng([seed, 7, kind == "ends"])
    settings = dict(learning_rate=round(float(rng.uniform(0.2, 0.6)), 2),
                    discount_factor=round(float(rng.uniform(0.75, 0.95)), 2),
                    max_epsilon=round(float(rng.uniform(0.7, 0.95)), 2),
                    # the short run's schedule goes below 0.1: a floor of the loop's own shows
                    min_epsilon=round(float(rng.uniform(0.01, 0.05) if kind == "ends"
                                            else rng.uniform(0.1, 0.25)), 2),
                    decay_rate=round(float(rng.uniform(0.04, 0.08)), 3), seed=int(rng.integers(1000)))
    if kind == "ends":
        limit = int(rng.integers(6, 10))
        config = Config(n_training_episodes=int(rng.integers(60, 90)),
                        max_steps=limit + int(rng.integers(2, 6)), **settings)
        env = _EndsAtTheLimit(TimeLimit(_CliffEnds(make_env(config.env_id)), limit))
        return env, config, f"a cliff that ends the episode ({limit}-step time limit)"
    config = Config(n_training_episodes=20, max_steps=int(rng.integers(10, 13)), **settings)
    return make_env(config.env_id), config, f"CliffWalking capped at {config.max_steps} steps"


def _greedy_set(row):
    best = max(row)
    return {a for a, value in enumerate(row) if value >= best - 1e-9}


def _replay(episodes, shape, config, *, update=tabular.q_learning_update, flag="terminated",
            stale=False, skip_last=False, fresh=False, lr=None, gamma=None, swap=False, moved=False,
            greedy=None, tables=None, numpy=False, dtype=None):
    """The Q-table an update rule makes of the steps a loop took (mistaken in the ways asked).

    greedy, a dict, receives per step the greedy actions of the state the action was chosen in,
    before and after the previous update (loops may choose either side of it); tables, a dict,
    receives a copy of the table for each (episode, step) it already holds as a key. The table
    is a list of lists (fast to index one cell at a time) unless numpy, or a dtype other than
    float64 (the learner's, so its rounding is replayed too), is asked for.
    """
    numpy = numpy or (dtype is not None and dtype != np.float64)
    lr = config.learning_rate if lr is None else lr
    gamma = config.discount_factor if gamma is None else gamma

    def zeros():
        return np.zeros(shape, dtype) if numpy else [[0.0] * shape[1] for _ in range(shape[0])]

    q = zeros()
    for i, e in enumerate(episodes):
        if fresh:
            q = zeros()
        last = None
        for t, (s, a, r, s2, term, trunc) in enumerate(e.steps):
            if greedy is not None:
                row = list(q[s])
                greedy[i, t] = _greedy_set(row)
                if last and last[0] == s:
                    row[last[1]] = last[2]
                    greedy[i, t] |= _greedy_set(row)
            if tables is not None and (i, t) in tables:
                tables[i, t] = np.array(q, dtype=float)
            done = {"terminated": term, "terminated or truncated": term or trunc,
                    "truncated": trunc, "never terminated": False,
                    "terminated and not truncated": term and not trunc}[flag]
            if skip_last and (term or trunc):
                continue
            state = e.start if stale else s
            last = (state, a, q[state][a])
            if swap:
                update(q, s2, a, r, state, done, lr, gamma)
            elif moved:
                update(q, s2, a, r, s2, done, lr, gamma)
            else:
                update(q, state, a, r, s2, done, lr, gamma)
    return np.array(q, dtype=dtype or float)


def _own_update(fn):
    """The learner's own q_learning_update that fn calls, or None (none, or the course's)."""
    own = getattr(fn, "__globals__", {}).get("q_learning_update")
    if callable(own) and own is not tabular.q_learning_update and _package_code(own) is None:
        return own
    return None


def _replayed(episodes, shape, config, changes):
    """_replay(..., **changes), or None if the learner's update it runs crashed or hung."""
    try:
        return call(lambda: _replay(episodes, shape, config, **changes), seconds=5)
    except ExerciseError:
        return None


class _LoopMistakes(ExerciseError):
    """Several loop mistakes explain the table of one run (short runs often cannot tell them apart)."""

    def __init__(self, names):
        super().__init__(mistakes.LOOP[names[0]])
        self.names = names

    def __reduce__(self):  # pickled whole: a check's verdict comes back from its child process
        return type(self), (self.names,)


def _check_table(fn, table, episodes, config):
    """Raise ExerciseError unless table is what Q-learning makes of the loop's steps.

    Returns the greedy actions at each step, as _replay gives them, and whether the table is
    what the learner's own update (not yet right) makes of them: the loop is right then, and
    only check_q_learning_update's part is lost.
    """
    if not table.any():
        raise ExerciseError(mistakes.LOOP["all zeros"])
    shape, greedy = table.shape, {}
    dtype = table.dtype if np.issubdtype(table.dtype, np.floating) else None
    want = _replay(episodes, shape, config, greedy=greedy, dtype=dtype)
    if np.allclose(table, want, rtol=1e-6, atol=1e-9):
        return greedy, False
    own = _own_update(fn)
    if own is not None:
        greedy = {}
        mine = _replayed(episodes, shape, config, dict(update=own, numpy=True, greedy=greedy))
        if mine is not None and mine.shape == shape and np.allclose(table, mine, rtol=1e-6,
                                                                      atol=1e-9):
            return greedy, True
    if dtype is not None and dtype != np.float64:
        raise ExerciseError(f"your Q-table is {dtype}: create it with np.zeros((n_states, "
                            "n_actions)), float64; the checker replays your steps and cannot "
                            f"follow {dtype}'s rounding")
    variants = {
        "terminated or truncated": dict(flag="terminated or truncated"),
        "truncated": dict(flag="truncated"), "never terminated": dict(flag="never terminated"),
        "terminated and not truncated": dict(flag="terminated and not truncated"),
        "stale state": dict(stale=True), "no last update": dict(skip_last=True),
        "table per episode": dict(fresh=True), "fixed settings": dict(lr=0.7, gamma=0.95),
        "swapped settings": dict(lr=config.discount_factor, gamma=config.learning_rate),
        "moved first": dict(moved=True), "swapped states": dict(swap=True),
    }
    # a loop mistake made with the learner's own update (which may index [s, a]) is that mistake
    updates = [{}] + ([dict(update=own, numpy=True)] if own is not None else [])
    for with_update in updates:
        matched = [name for name, changes in variants.items()
                   if (replayed := _replayed(episodes, shape, config, {**changes, **with_update}))
                   is not None and np.allclose(table, replayed, rtol=1e-6, atol=1e-9)]
        if len(matched) == 1:
            raise ExerciseError(mistakes.LOOP[matched[0]])
        if matched:
            raise _LoopMistakes(matched)
    s, a = np.unravel_index(np.argmax(np.abs(table - want)), shape)
    raise ExerciseError(
        f"the Q-table your loop returned is not what Q-learning makes of the steps it took: "
        f"Qtable[{s}, {a}] is {show(want[s, a], table[s, a])[1]}, the steps give "
        f"{show(want[s, a], table[s, a])[0]}. Call "
        "q_learning_update(Qtable, state, action, reward, new_state, terminated, "
        "config.learning_rate, config.discount_factor) once after every env.step")


def _shape(env):
    return env.observation_space.n, env.action_space.n


def _check_exploring(env, log, config, greedy, dtype=None):
    """Raise ExerciseError unless every action was greedy, or random with the episode's epsilon."""
    if any(event[0] == "sample" for event in log):
        raise ExerciseError(mistakes.ACTION_SPACE_SAMPLE)
    ds = decisions(log, env.episodes)
    keys = sorted(ds)
    for k in keys:
        if any(after for _, _, after in ds[k].draws) and not ds[k].drawn(ds[k].action):
            raise ExerciseError(mistakes.IGNORED_ACTION)
    n_actions, n_states = env.action_space.n, env.observation_space.n
    labels = [explored(ds[k], greedy[k], n_actions) for k in keys]
    off = [k for k, label in zip(keys, labels) if label is None and ds[k].action not in greedy[k]
           and not ds[k].drawn(ds[k].action)]
    if off:
        if not any(ds[k].draws or ds[k].coins for k in keys):
            raise ExerciseError(mistakes.OTHER_GENERATOR)
        tables = dict.fromkeys(off)
        _replay(env.episodes, _shape(env), config, tables=tables, dtype=dtype)
        steps = [(tables[e, t], *env.episodes[e].steps[t][:2], env.episodes[e].start) for e, t in off]
        raise ExerciseError(_greedy_mistake(steps, "when not exploring,"))
    for k, label in zip(keys, labels):
        if label:
            d = without_ties(ds[k], greedy[k], n_actions)
            options = next(o for o, v, _ in reversed(d.draws) if v == d.action)
            message = mistakes.exploring_draw(options, n_actions, n_states, greedy[k], d.action)
            if message:
                raise ExerciseError(message)
    probabilities, inconsistent = explore_probabilities([ds[k] for k in keys], labels)
    if inconsistent:
        raise ExerciseError("the checker could not tell when your loop explores: choose each "
                            "action with epsilon_greedy(Qtable, state, epsilon, rng)")
    per_episode = {}
    for (e, _), p in zip(keys, probabilities):
        if p is not None:
            per_episode.setdefault(e, []).append(p)
    if any(max(ps) - min(ps) > 1e-9 for ps in per_episode.values()):
        raise ExerciseError(mistakes.EPSILON_PER_STEP)
    episodes = sorted(per_episode)
    got = [per_episode[e][0] for e in episodes]
    lo, hi, rate = config.min_epsilon, config.max_epsilon, config.decay_rate
    want = [tabular.decay_epsilon(e, lo, hi, rate) for e in episodes]
    if all(close(g, w) for g, w in zip(got, want)):
        return
    article = Config()
    variants = [(m, [f(e, lo, hi, rate) for e in episodes]) for m, f in mistakes.DECAY] + [
        (mistakes.INVERTED, [1 - w for w in want]),
        (mistakes.NEVER_EXPLORES, [0.0] * len(want)), (mistakes.ALWAYS_EXPLORES, [1.0] * len(want)),
        (mistakes.CONSTANT_EPSILON, [hi] * len(want)),
        (mistakes.HARD_CODED_SCHEDULE, [tabular.decay_epsilon(e, article.min_epsilon,
                                                               article.max_epsilon,
                                                               article.decay_rate) for e in episodes])]
    message = name_mistake(got, want, variants)
    if message:
        raise ExerciseError(message)
    floor = min(got)
    if floor > min(want) + 1e-9 and all(close(g, max(w, floor)) for g, w in zip(got, want)):
        raise ExerciseError(f"your loop never explored with an epsilon below {floor:.4g}, but the "
                            f"schedule goes down to {min(want):.4g}: use the epsilon decay_epsilon "
                            "gives, with no floor of your own (config.min_epsilon is the floor)")
    if len(set(got)) == 1:
        raise ExerciseError(f"your loop explored with epsilon {got[0]:.4g} in every episode: "
                            + mistakes.CONSTANT_EPSILON)
    i = next(i for i, (g, w) in enumerate(zip(got, want)) if not close(g, w))
    w, g = show(want[i], got[i])
    raise ExerciseError(f"in episode {episodes[i]} your loop explored with epsilon {g}; "
                        f"the schedule gives decay_epsilon({episodes[i]}, config.min_epsilon, "
                        f"config.max_epsilon, config.decay_rate) = {w}")


def _watched_training(fn, env, config, rng_seed, env_seed, seconds=None):
    """Run the learner's train on a watched env and probe rng, and judge everything it did."""
    log = []
    rng = ProbeRng(rng_seed, log)
    watched = WatchedEnv(env, config.max_steps, config.n_training_episodes, env_seed, log, rng)
    with GlobalRandomness() as randomness:  # a copy: the checker judges by the config it chose
        table = call(fn, watched, copy.deepcopy(config), rng, seconds=seconds, stuck=_stuck(watched))
    _check_episodes(watched, config.n_training_episodes, config.max_steps)
    if randomness.used:
        raise ExerciseError(mistakes.GLOBAL_RANDOM)
    shape = (int(watched.observation_space.n), int(watched.action_space.n))
    if not isinstance(table, np.ndarray) or table.shape != shape:
        raise ExerciseError(f"return the Q-table, a numpy array of shape {shape}; got "
                            f"{getattr(table, 'shape', type(table).__name__)}")
    seeds = [e.seed for e in watched.episodes]
    if len(seeds) > 1 and seeds[0] is not None and seeds.count(seeds[0]) == len(seeds):
        raise ExerciseError("you reset with the same seed in every episode, so on a random world "
                            "every episode would replay the same luck: seed only the first reset")
    greedy, own_update = _check_table(fn, table, watched.episodes, config)
    _check_exploring(watched, log, config, greedy, table.dtype)
    return table, own_update


def short_runs(seed):
    """The checker's two short runs (env, config, label, time limit): one that ends, one at its cap."""
    return [(*_probe(seed, kind), None) for kind in ("ends", "cap")]


def watch_runs(fn, runs, seed):
    """The learner's train watched on each run: (the last table, whether it called its own wrong
    update, what was watched). A loop mistake the first run cannot tell from another is decided
    by the next; ExerciseError names it."""
    table, seen, own_update, suspects = None, [], False, None
    for env, run, label, seconds in runs:
        run_seed = [run.seed, seed] if label or seed else run.seed
        try:
            table, own = _watched_training(fn, env, run, run_seed, seed, seconds)
        except _LoopMistakes as mistake:  # the next run may tell them apart
            suspects = [n for n in suspects or mistake.names if n in mistake.names] or suspects
            if len(suspects) == 1:
                break
            continue
        own_update |= own
        seen.append(f"{run.n_training_episodes} episodes on {label}")
    if suspects:
        raise ExerciseError(mistakes.LOOP[suspects[0]])
    return table, own_update, seen


TRAIN_EPISODES = 500
"""Most episodes of the learner's own config the checker watches (the article's 100,000: minutes)."""
TRAIN_TIME_LIMIT = 30.0
"""Seconds the run on the learner's config may take. The short runs before it have the usual
limit, so a loop that never ends is stopped there, within seconds."""


@checker
def check_train(fn: Callable, config: Config, *, seed: int = 0) -> None:
    """train(env, config, rng) -> Qtable, watched on two short runs of the checker's and on config."""
    refuse_the_package(fn, "train")
    if not isinstance(config, Config):
        raise ExerciseError(f"pass a Config as the second argument, got {type(config).__name__}")
    # read before the learner's code runs, which gets copies only
    mine = config.replace(n_training_episodes=min(config.n_training_episodes, TRAIN_EPISODES))
    runs = short_runs(seed) + [(make_env(mine.env_id), mine, "", TRAIN_TIME_LIMIT)]
    table, own_update, seen = watch_runs(fn, runs, seed)
    # one greedy episode from a fixed start, so the verdict reads the same every run
    score, _ = evaluation.evaluate_agent(make_env(mine.env_id), mine.max_steps, 1, table, [mine.seed])
    note = f"; the loop is right, but {mistakes.OWN_UPDATE}" if own_update else ""
    passed("train", f"watched {seen[0]}, {seen[1]} and {mine.n_training_episodes} of your config "
                    f"(greedy reward afterwards: {score:g}){note}")
