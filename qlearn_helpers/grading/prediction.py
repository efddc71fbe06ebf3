"""Checker of exercise 4, td0_prediction: the learner's loop, watched while it runs.

As for the training loop, the learner's function gets a `WatchedEnv` (every reset and step
logged) and a `ProbeRng` that also logs the probabilities each `rng.choice` was asked to draw
with. The checker then asks three things of what the loop did: did it play the episodes
properly (a reset each, at most max_steps steps, a break at the end), was every action drawn
from the policy, `rng.choice(n_actions, p=policy[state])`, and is the V it returned exactly
what TD(0) makes of the steps it took? When not, it replays the steps with each typical
mistake (`PREDICTION_MISTAKES`) to name the one the learner made.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import gymnasium as gym
import numpy as np
from gymnasium.wrappers import TimeLimit

from ..course import prediction as package
from ..worlds import make_env
from .judging import ExerciseError, call, checker, close, name_mistake, passed, show
from .probes import GlobalRandomness, ProbeRng, WatchedEnv

# --- the worlds of the cases ---------------------------------------------------------------------


class _CliffEnds(gym.Wrapper):
    """CliffWalking where a fall also ends the episode, on the start cell: V(start) is learned,
    so a future kept after a terminal step changes the values."""

    def step(self, action):
        state, reward, terminated, truncated, info = self.env.step(action)
        return state, reward, terminated or reward == -100, truncated, info


class _Chain(gym.Env):
    """Three cells in a row, actions left, stay and right; right from the last cell ends the episode.

    Each (cell, action) pays its own reward. The step that ends the episode reports cell 0 as
    the next state, whose value is not 0, so bootstrapping from it shows.
    """

    observation_space = gym.spaces.Discrete(3)
    action_space = gym.spaces.Discrete(3)

    def __init__(self, rewards: np.ndarray):
        self.rewards, self.cell = rewards, 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.cell = 0
        return 0, {}

    def step(self, action):
        reward = float(self.rewards[self.cell, action])
        if self.cell == 2 and action == 2:
            self.cell = 0
            return 0, reward, True, False, {}
        self.cell = max(0, self.cell - 1) if action == 0 else self.cell + (action == 2)
        return self.cell, reward, False, False, {}


def _cases(seed):
    """(what, env, policy, n_episodes, learning_rate, discount_factor, max_steps), fully seeded."""
    rng = np.random.default_rng([seed, 8])

    def settings(gamma=None):
        return (round(float(rng.uniform(0.2, 0.8)), 2),
                round(float(rng.uniform(0.75, 0.95)), 2) if gamma is None else gamma)

    def random_policy(n_states, n_actions, zeros=True):
        policy = rng.dirichlet(np.ones(n_actions), size=n_states)
        if zeros:  # one impossible action per state: a uniform draw would take it
            policy[np.arange(n_states), rng.integers(n_actions, size=n_states)] = 0
            policy /= policy.sum(axis=1, keepdims=True)
        return policy

    def chain_policy(push):
        policy = rng.dirichlet(np.ones(3), size=3) + [0, 0, push]  # push: how likely right is
        policy[np.arange(3), rng.integers(2, size=3)] = 0  # left or stay impossible, cell by cell
        return policy / policy.sum(axis=1, keepdims=True)

    def chain(steps, push):
        rewards = np.round(rng.normal(0, 2, size=(3, 3)), 2)
        return (f"a 3-cell chain of the checker's own, with a {steps}-step time limit",
                TimeLimit(_Chain(rewards), steps), chain_policy(push), 20, *settings(), steps + 3)

    limit = int(rng.integers(6, 10))
    return [
        ("the walker on CliffWalking", make_env("CliffWalking-v1"),
         package.cliff_walker(round(float(rng.uniform(0.2, 0.4)), 2)), 3, *settings(), 60),
        (f"a cliff whose falls end the episode, with a {limit}-step time limit",
         TimeLimit(_CliffEnds(make_env("CliffWalking-v1")), limit), package.cliff_walker(0.5), 12,
         *settings(), limit + int(rng.integers(2, 6))),
        chain(3, 0.6),  # both ends often: the goal, and the time limit
        chain(5, 0.1),
        ("the slippery cliff", make_env("CliffWalkingSlippery-v1"), random_policy(48, 4, zeros=False), 4,
         *settings(), 30),
        ("always up at discount_factor 1, where no episode ends by itself", make_env("CliffWalking-v1"),
         package.soft_policy(np.zeros(48, dtype=int), 4, 0.0), 3, *settings(gamma=1.0),
         int(rng.integers(15, 25))),
    ]


# --- watching the draws ------------------------------------------------------------------------


class _PolicyRng(ProbeRng):
    """A ProbeRng that also logs what each rng.choice drew and with which probabilities p."""

    def choice(self, a, size=None, replace=True, p=None, axis=0, shuffle=True):
        value = super().choice(a, size, replace, p, axis, shuffle)
        if not self.inside:
            drawn = value if size is None else np.ravel(value)[0]
            weights = None if p is None else np.asarray(p, dtype=float).ravel().copy()
            self.log.append(("choice", drawn, weights))
        return value


def _windows(log):
    """{(episode, step): the events logged since the previous step or reset} from a log."""
    out, since = {}, []
    for event in log:
        if event[0] == "step":
            out[event[1], event[2]] = since
        if event[0] in ("step", "reset"):
            since = []
        else:
            since = since + [event]
    return out


def _check_actions(env, log, policy):
    """Raise ExerciseError unless every action came from rng.choice with p=policy[state]."""
    if any(event[0] == "sample" for event in log):
        raise ExerciseError("env.action_space.sample() draws uniformly, from the env's own generator: "
                            "draw each action from the policy, rng.choice(n_actions, p=policy[state])")
    windows, off = _windows(log), []
    for e, episode in enumerate(env.episodes):
        for t, (state, action, *_) in enumerate(episode.steps):
            events = windows.get((e, t), [])
            choices = [(v, p) for _, v, p in (x for x in events if x[0] == "choice")]
            right = [v for v, p in choices if p is not None and p.shape == policy[state].shape
                     and np.allclose(p, policy[state])]
            if action in right:
                continue
            if right:
                raise ExerciseError("your loop drew an action from the policy but stepped with another "
                                    "one: pass env.step the action rng.choice gave")
            weighted = [p for v, p in choices if v == action and p is not None
                        and p.shape == policy[state].shape]
            if weighted:
                previous = episode.steps[t - 1][0] if t else None
                off.append((state, weighted[-1], episode.start, previous))
                continue
            drawn = [x for x in events if x[0] == "draw" and x[2] == action]
            if any(x[0] == "choice" and x[2] is None for x in events) or drawn:
                raise ExerciseError("the action was drawn uniformly, as if every action were equally "
                                    "likely: give rng.choice the policy's probabilities, "
                                    "rng.choice(n_actions, p=policy[state])")
            if action == int(np.argmax(policy[state])):
                raise ExerciseError("your loop took the policy's most likely action, "
                                    "np.argmax(policy[state]): the policy gives every action a "
                                    "probability, so draw it, "
                                    "rng.choice(n_actions, p=policy[state])")
            raise ExerciseError("an action did not come from the rng argument: draw each one with "
                                "rng.choice(n_actions, p=policy[state]), so the checker (and a seed) can "
                                "follow it")
    if not off:
        return
    if all(np.allclose(p, policy[start]) for _, p, start, _ in off):
        raise ExerciseError("every action was drawn for the state the episode started in: after each "
                            "step set state = new_state, so the next action is drawn where the agent "
                            "now is")
    if all(previous is not None and np.allclose(p, policy[previous]) for _, p, _, previous in off):
        raise ExerciseError("each action was drawn for the state before the last step: draw the next "
                            "action from policy[new_state], or after state = new_state")
    state, p, _, _ = off[0]
    raise ExerciseError(f"in state {state} the action was drawn with p={np.round(p, 3).tolist()}, but the "
                        f"policy's row is policy[{state}] = {np.round(policy[state], 3).tolist()}: draw "
                        "with rng.choice(n_actions, p=policy[state])")


ONE_RESET = ("env.reset() was called once for {n} episodes: reset at the start of every episode, "
             "inside the episode loop")


def _check_episodes(env, n_episodes, max_steps):
    """Raise ExerciseError unless the loop reset once per episode, unseeded, and stopped each one properly."""
    if env.stopped:  # the learner's code caught the checker's Stop and went on
        raise ExerciseError(env.stopped)
    episodes = env.episodes
    if not sum(len(e.steps) for e in episodes):
        raise ExerciseError("your loop never called env.step on the env it was given: play the env "
                            "argument (the checker watches it)")
    if len(episodes) == 1 < n_episodes:
        raise ExerciseError(ONE_RESET.format(n=n_episodes))
    if len(episodes) != n_episodes:
        raise ExerciseError(f"play n_episodes={n_episodes} episodes: env.reset() was called "
                            f"{len(episodes)} times (once at the start of each episode)")
    if any(e.seed is not None for e in episodes):
        raise ExerciseError("reset without a seed, env.reset(): the rng argument is the only seed "
                            "the function needs, and a seed on every reset would replay the same luck")
    for i, e in enumerate(episodes):
        if len(e.steps) > max_steps:
            raise ExerciseError(f"episode {i} took {len(e.steps)} steps, more than max_steps={max_steps}: "
                                "for step in range(max_steps) takes max_steps steps")
        if e.after_end:
            raise ExerciseError("you kept calling env.step after the episode had ended: break out of "
                                "the step loop when terminated or truncated")
        if not e.ended and len(e.steps) < max_steps:
            raise ExerciseError(f"episode {i} stopped after {len(e.steps)} steps although it had not "
                                f"ended: run up to max_steps={max_steps} steps and stop only when "
                                "terminated or truncated")


def _values(result, n_states):
    """result as a float64 vector of n_states values, or ExerciseError saying what it is instead."""
    if isinstance(result, (float, int, np.floating, np.integer)) and not isinstance(result, bool):
        raise ExerciseError("return V, the array of one value per state, not one number (the TD error?)")
    if result is None:
        raise ExerciseError("your function returns nothing: return V, the array of values")
    if isinstance(result, (list, tuple)):
        raise ExerciseError(f"return V as a numpy array, np.zeros(n_states) updated in place, not a "
                            f"{type(result).__name__}")
    if not isinstance(result, np.ndarray):
        raise ExerciseError(f"return V, a numpy array of {n_states} values; got {type(result).__name__}")
    if result.ndim == 2:
        raise ExerciseError(f"return one value per state, an array of shape ({n_states},), not a table "
                            f"of shape {result.shape}: TD(0) here learns V(s), not Q(s, a)")
    if result.shape != (n_states,):
        raise ExerciseError(f"return one value per state: shape ({n_states},), got {result.shape}")
    if not np.issubdtype(result.dtype, np.floating):
        raise ExerciseError(f"V must hold floats, np.zeros(n_states); got {result.dtype}, which rounds "
                            "every update away")
    if result.dtype != np.float64:
        raise ExerciseError(f"V must be float64, np.zeros(n_states); {result.dtype} rounds the updates")
    return result


# --- replaying the steps, rightly and wrongly ----------------------------------------------------


def _td(episodes, n_states, lr, gamma, *, ends="terminated", discount="future", sign=1, rate="alpha",
        where="state", fresh=False, skip_last=False):
    """V as TD(0) makes it of the steps taken (episodes: lists of (s, a, r, s', terminated,
    truncated)), or as a mistaken version does. The defaults are the right rule."""
    V = np.zeros(n_states)
    visits = np.zeros(n_states)
    for steps in episodes:
        if fresh:
            V = np.zeros(n_states)
        for s, _, r, s2, terminated, truncated in steps:
            if skip_last and (terminated or truncated):
                continue
            if where == "advanced":  # the loop set state = new_state before the update
                s = s2
            elif where == "swapped":
                s, s2 = s2, s
            end = {"terminated": terminated, "never": False, "either": terminated or truncated}[ends]
            future = 0.0 if end else V[s2]
            target = {"future": r + gamma * future, "none": r + future,
                      "all": gamma * (r + future)}[discount]
            visits[s] += 1
            step = 1 / visits[s] if rate == "count" else lr
            if rate == "none":
                V[s] = target
            elif rate == "no_minus":
                V[s] += lr * target
            else:
                V[s] += sign * step * (target - V[s])
    return V


def _mc(episodes, n_states, lr, gamma, *, first=True, average=False):
    """V as Monte Carlo makes it of the same steps: each episode's returns, applied at its end."""
    V, visits = np.zeros(n_states), np.zeros(n_states)
    for steps in episodes:
        G, returns = 0.0, []
        for s, _, r, *_ in reversed(steps):
            G = r + gamma * G
            returns.append((s, G))
        if first:
            returns = list({s: G for s, G in returns}.items())  # the earliest visit's G is last: it wins
        for s, G in returns:
            visits[s] += 1
            V[s] += (1 / visits[s] if average else lr) * (G - V[s])
    return V


MC = ("you updated V only at the end of each episode, from the returns that followed: that is "
      "Monte Carlo. TD(0) updates V[state] after every env.step, towards reward + "
      "discount_factor * V[new_state]")

PREDICTION_MISTAKES: list[tuple[str, Callable[..., np.ndarray]]] = [
    ("forgot the discount: the target is reward + discount_factor * V[new_state]",
     partial(_td, discount="none")),
    ("discount only the future: reward + discount_factor * V[new_state], not "
     "discount_factor * (reward + V[new_state])", partial(_td, discount="all")),
    ("when terminated is True there is no next state: the target is the reward alone (drop "
     "discount_factor * V[new_state])", partial(_td, ends="never")),
    ("the future was dropped on a step that was only truncated (the time limit): the next state "
     "still has a value, so drop it only when terminated", partial(_td, ends="either")),
    ("the TD error has the wrong sign: V[state] += learning_rate * (target - V[state])",
     partial(_td, sign=-1)),
    ("forgot the learning rate: move V[state] only learning_rate of the way, "
     "V[state] += learning_rate * (target - V[state])", partial(_td, rate="none")),
    ("the TD error subtracts the old value: V[state] += learning_rate * (target - V[state]), "
     "not learning_rate * target", partial(_td, rate="no_minus")),
    ("your step size is 1 / (number of visits), a running average: TD(0) moves by the fixed "
     "learning_rate", partial(_td, rate="count")),
    ("the update wrote V[new_state]: set state = new_state only after the update, which changes "
     "V[state], the state the action was taken in", partial(_td, where="advanced")),
    ("state and new_state are swapped in your update: V[state] moves towards reward + "
     "discount_factor * V[new_state]", partial(_td, where="swapped")),
    ("you started from a new V in every episode: create it once, before the episode loop",
     partial(_td, fresh=True)),
    ("your loop breaks before it learns from the last step of an episode: update first, then break",
     partial(_td, skip_last=True)),
    ("learning_rate and discount_factor are swapped in your update",
     lambda episodes, n, lr, gamma: _td(episodes, n, gamma, lr)),
    (MC, _mc),
    (MC, partial(_mc, first=False)),
    (MC, partial(_mc, average=True)),
    (MC, partial(_mc, first=False, average=True)),
]
"""(message, replay) of each typical mistake; a replay is called (episodes, n_states, lr, gamma)."""


def _refuse_the_package(fn):
    """ExerciseError if fn is the package's td0_prediction, or calls it."""
    own = (package.td0_prediction, package.mc_prediction, package)
    names = getattr(getattr(fn, "__code__", None), "co_names", ())
    found = getattr(fn, "__globals__", {})
    if fn in own[:2] or any(found.get(name) is obj for name in names for obj in own):
        raise ExerciseError("that is the package's own td0_prediction: write the loop yourself "
                            "(the chapter's boxed algorithm says every step)")


@checker
def check_td0_prediction(fn: Callable, *, seed: int = 0) -> None:
    """td0_prediction(env, policy, n_episodes, learning_rate, discount_factor, rng, max_steps) -> V."""
    _refuse_the_package(fn)
    cases, got, want, played = _cases(seed), [], [], []
    for k, (_, env, policy, n_episodes, lr, gamma, max_steps) in enumerate(cases):
        log = []
        rng = _PolicyRng([seed, 8, k], log)
        watched = WatchedEnv(env, max_steps, n_episodes, seed * 100 + k, log, rng)
        given = policy.copy()
        with GlobalRandomness() as randomness:
            result = call(fn, watched, given, n_episodes, lr, gamma, rng, max_steps)
        _check_episodes(watched, n_episodes, max_steps)
        if randomness.used:
            raise ExerciseError("you drew from np.random (or Python's random), not from the rng "
                                "argument: rng.choice(n_actions, p=policy[state])")
        if not np.array_equal(given, policy):
            raise ExerciseError("td0_prediction changed the policy: it only reads policy[state]")
        n_states = int(env.observation_space.n)
        V = _values(result, n_states)
        _check_actions(watched, log, policy)
        episodes = [e.steps for e in watched.episodes]
        got.append(V.copy())
        want.append(_td(episodes, n_states, lr, gamma))
        played.append((episodes, n_states, lr, gamma))
    if not all(close(g, w) for g, w in zip(got, want)):
        variants = [(message, [replay(*p) for p in played]) for message, replay in PREDICTION_MISTAKES]
        message = name_mistake(got, want, variants)
        if message:
            raise ExerciseError(message)
        i = next(i for i, (g, w) in enumerate(zip(got, want)) if not close(g, w))
        s = int(np.argmax(np.abs(got[i] - want[i])))
        w, g = show(want[i][s], got[i][s])
        raise ExerciseError(f"on {cases[i][0]} your V[{s}] is {g}, but TD(0) on the steps your loop "
                            f"took gives {w}: after every env.step, V[state] += learning_rate * "
                            "(target - V[state]), with target = reward + discount_factor * "
                            "V[new_state], or the reward alone when terminated")
    n_steps = sum(len(steps) for episodes, *_ in played for steps in episodes)
    passed("td0_prediction", f"watched {n_steps} steps on {len(cases)} worlds: an update after every "
           "step, the future dropped only when terminated, every action drawn from the policy")
