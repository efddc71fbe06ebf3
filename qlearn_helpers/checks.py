"""Exercise checkers: run the learner's function, compare with the package's, name the mistake.

Each check_* returns quietly with a "correct" line, or raises ExerciseError,
which Jupyter shows as one short message instead of a traceback.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from . import evaluation, policies, updates
from .env import make_env


class ExerciseError(AssertionError):
    """A failed check; its message says what to fix."""

    def _render_traceback_(self):
        # IPython calls this instead of printing a traceback.
        return [f"\x1b[31m✗ {self.args[0]}\x1b[0m"]


def _passed(name, detail=""):
    print(f"✓ {name} is correct{': ' + detail if detail else ''}")


def _call(fn, *args):
    """Call the learner's fn; turn 'not written yet' and crashes into ExerciseError."""
    name = getattr(fn, "__name__", "your function")
    try:
        return fn(*args)
    except NotImplementedError:
        raise ExerciseError(f"{name} is not written yet: replace `raise NotImplementedError` "
                            "with your code, run its cell, then run this check again.") from None
    except ExerciseError:
        raise
    except Exception as err:  # the learner's bug, shown in one line
        raise ExerciseError(f"calling {name} raised {type(err).__name__}: {err}") from None


def check_initialize_q_table(fn):
    """initialize_q_table(state_space, action_space) must give float zeros, states x actions."""
    for n_states, n_actions in [(48, 4), (16, 4), (500, 6)]:
        table = _call(fn, n_states, n_actions)
        if not isinstance(table, np.ndarray):
            raise ExerciseError(f"return a numpy array (np.zeros), not {type(table).__name__}")
        if table.shape == (n_actions, n_states):
            raise ExerciseError("the shape is transposed: one row per state, one column per action")
        if table.shape != (n_states, n_actions):
            raise ExerciseError(f"for {n_states} states and {n_actions} actions the shape must be "
                                f"({n_states}, {n_actions}), got {table.shape}")
        if table.any():
            raise ExerciseError("every entry must start at 0: the agent knows nothing yet")
        if not np.issubdtype(table.dtype, np.floating):
            raise ExerciseError(f"use floats (np.zeros does), not {table.dtype}: "
                                "Q-values will be fractions")
    _passed("initialize_q_table")


def _actions(fn, table, state, epsilon, rng, n):
    return np.array([_call(fn, table, state, epsilon, rng) for _ in range(n)])


def check_epsilon_greedy(fn):
    """epsilon_greedy(Qtable, state, epsilon, rng): greedy at 0, uniform at 1, rng-driven."""
    rng = np.random.default_rng(0)
    for _ in range(40):
        table = rng.normal(size=(6, 4))
        state = int(rng.integers(6))
        action = _call(fn, table, state, 0.0, np.random.default_rng(1))
        if action != int(np.argmax(table[state])):
            if action == int(np.argmax(table)) or action == int(np.argmax(table, axis=0)[state]):
                raise ExerciseError("argmax over the wrong axis: take np.argmax(Qtable[state]), "
                                    "the best action of this state's row")
            if action == int(np.argmin(table[state])):
                raise ExerciseError("with epsilon 0 you picked the worst action: use argmax, not argmin")
            raise ExerciseError("with epsilon 0 the action must always be the greedy one, "
                                "np.argmax(Qtable[state])")
    table = np.array([[0.0, 0.0, 5.0, 0.0]])
    draws = 4_000
    counts = np.bincount(_actions(fn, table, 0, 1.0, np.random.default_rng(2), draws), minlength=4)
    if counts[2] == draws:
        raise ExerciseError("with epsilon 1 the action was always the greedy one: explore when "
                            "rng.random() < epsilon (not the other way round)")
    if counts.min() < 0.2 * draws or counts.max() > 0.3 * draws:
        raise ExerciseError(f"with epsilon 1 every action should come up about 1/4 of the time; "
                            f"counts were {counts.tolist()} (draw with rng.integers(n_actions))")
    share = np.mean(_actions(fn, table, 0, 0.5, np.random.default_rng(3), draws) == 2)
    if abs(share - 0.625) > 0.04:
        raise ExerciseError(f"with epsilon 0.5 the greedy action should come up 5/8 of the time "
                            f"(half greedy, plus a quarter of the random half), got {share:.2f}")
    a = _actions(fn, table, 0, 0.5, np.random.default_rng(4), 200)
    b = _actions(fn, table, 0, 0.5, np.random.default_rng(4), 200)
    if not np.array_equal(a, b):
        raise ExerciseError("draw every random number from the rng argument (rng.random(), "
                            "rng.integers()), so a seed reproduces the run")
    _passed("epsilon_greedy")


def check_decay_epsilon(fn):
    """decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate) against the package's."""
    cases = [(0, 0.05, 1.0, 0.0005), (1000, 0.05, 1.0, 0.0005), (5000, 0.05, 1.0, 0.0005),
             (30, 0.1, 0.8, 0.05), (7, 0.2, 0.2, 0.3)]
    for episode, lo, hi, rate in cases:
        got = _call(fn, episode, lo, hi, rate)
        want = policies.decay_epsilon(episode, lo, hi, rate)
        if np.isclose(got, want):
            continue
        if episode == 0:
            raise ExerciseError(f"at episode 0 epsilon must be max_epsilon={hi}, got {got}")
        if got > hi:
            raise ExerciseError("epsilon grows with the episodes: the exponent must be "
                                "negative, exp(-decay_rate * episode)")
        if np.isclose(got, lo + (hi - lo) * max(0.0, 1 - rate * episode)):
            raise ExerciseError("that is a linear decay; the course uses the exponential one")
        raise ExerciseError(f"decay_epsilon{(episode, lo, hi, rate)} should be {want:.4f}, got "
                            f"{got}: min_epsilon + (max_epsilon - min_epsilon) * exp(-decay_rate * episode)")
    _passed("decay_epsilon")


def _update_mistakes(q, c, future):
    """New Q[s, a] that common wrong versions of an update would give: [(value, message)]."""
    old, r, lr, gamma = q[c["s"], c["a"]], c["r"], c["lr"], c["gamma"]
    return [
        (old + lr * (r + future - old), "forgot the discount: multiply the next state's value "
                                        "by discount_factor"),
        (old + lr * (r + gamma * q[c["s2"]].min() - old), "used min instead of max of the next "
                                                          "state's values"),
        (old + lr * (r + gamma * future - old), "bootstrapped from a terminal state: when "
                                                "terminated, the target is the reward alone"),
        (old - lr * (r + gamma * future - old), "the TD error has the wrong sign: target - "
                                                "Q[state, action]"),
        (r + gamma * future, "forgot the learning rate: move only learning_rate of the way to "
                             "the target"),
    ]


def _random_transitions(n=12, seed=0):
    """Random Q-tables and transitions, every third one terminal."""
    rng = np.random.default_rng(seed)
    for i in range(n):
        yield rng.normal(size=(8, 4)), {
            "s": int(rng.integers(8)), "a": int(rng.integers(4)), "r": float(rng.normal()),
            "s2": int(rng.integers(8)), "a2": int(rng.integers(4)), "done": i % 3 == 0,
            "lr": [0.7, 0.5, 0.1][i % 3], "gamma": [0.95, 0.9, 0.5][i % 2]}


def _check_update(fn, name, call, future, extra_mistakes=()):
    """Compare the learner's update with the package's (call(f, q, case)) on random transitions."""
    reference = getattr(updates, name)
    for q, c in _random_transitions():
        want_q = q.copy()
        want_td = call(reference, want_q, c)
        got_q = q.copy()
        got_td = call(lambda *args: _call(fn, *args), got_q, c)
        s, a = c["s"], c["a"]
        changed = np.argwhere(~np.isclose(got_q, q))
        if len(changed) == 0:
            if got_td is not None and np.isclose(got_td, want_q[s, a]):
                raise ExerciseError("you returned the new value; write it into Qtable[state, action] "
                                    "and return the TD error")
            raise ExerciseError("Qtable did not change: update Qtable[state, action] in place")
        if len(changed) > 1 or tuple(changed[0]) != (s, a):
            raise ExerciseError("only Qtable[state, action] may change")
        if not np.isclose(got_q[s, a], want_q[s, a]):
            for value, message in [*extra_mistakes(q, c), *_update_mistakes(q, c, future(q, c))]:
                if np.isclose(got_q[s, a], value):
                    raise ExerciseError(message)
            raise ExerciseError(f"Q[state, action] should become {want_q[s, a]:.4f}, got "
                                f"{got_q[s, a]:.4f} (terminated={c['done']})")
        if got_td is None or not np.isclose(got_td, want_td):
            raise ExerciseError(f"return the TD error, target - old Q[state, action] "
                                f"(here {want_td:.4f}), got {got_td}")
    _passed(name, "it matches the package on 12 random transitions, terminal ones included")


def check_q_learning_update(fn):
    """q_learning_update(Qtable, state, action, reward, new_state, terminated, lr, gamma)."""
    _check_update(fn, "q_learning_update",
                  lambda f, q, c: f(q, c["s"], c["a"], c["r"], c["s2"], c["done"], c["lr"], c["gamma"]),
                  future=lambda q, c: q[c["s2"]].max(), extra_mistakes=lambda q, c: [])


def check_sarsa_update(fn):
    """sarsa_update(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma)."""
    def q_learning_instead(q, c):
        old = q[c["s"], c["a"]]
        target = c["r"] + (0 if c["done"] else c["gamma"] * q[c["s2"]].max())
        return [(old + c["lr"] * (target - old), "that is Q-learning's target (the best next "
                 "action); SARSA uses the action it will really take, Qtable[new_state, new_action]")]

    _check_update(fn, "sarsa_update",
                  lambda f, q, c: f(q, c["s"], c["a"], c["r"], c["s2"], c["a2"], c["done"], c["lr"],
                                    c["gamma"]),
                  future=lambda q, c: q[c["s2"], c["a2"]], extra_mistakes=q_learning_instead)


class _StepWatcher(gym.Wrapper):
    """Counts episodes and their lengths, and steps taken after an episode had ended."""

    def __init__(self, env):
        super().__init__(env)
        self.after_end, self.lengths, self.done = 0, [], True

    def reset(self, **kwargs):
        self.lengths.append(0)
        self.done = False
        return self.env.reset(**kwargs)

    def step(self, action):
        self.after_end += self.done
        out = self.env.step(action)
        self.lengths[-1] += 1
        self.done = out[2] or out[3]
        return out


def check_train(fn, config):
    """train(env, config, rng) -> Qtable: steps within limits and learns the 13-step path."""
    watcher = _StepWatcher(make_env(config.env_id))
    table = _call(fn, watcher, config, np.random.default_rng(config.seed))
    shape = (watcher.observation_space.n, watcher.action_space.n)
    if not isinstance(table, np.ndarray) or table.shape != shape:
        raise ExerciseError(f"return the Q-table, a numpy array of shape {shape}")
    if not table.any():
        raise ExerciseError("the Q-table is still all zeros: call the update at every step")
    if len(watcher.lengths) != config.n_training_episodes:
        raise ExerciseError(f"reset the env once per episode: {config.n_training_episodes} "
                            f"episodes, but reset was called {len(watcher.lengths)} times")
    if watcher.after_end:
        raise ExerciseError("you kept stepping after the episode ended: break when "
                            "terminated or truncated")
    if max(watcher.lengths) > config.max_steps:
        raise ExerciseError(f"an episode ran {max(watcher.lengths)} steps: stop after max_steps="
                            f"{config.max_steps}, CliffWalking has no time limit of its own")
    mean, _ = evaluation.evaluate_agent(make_env(config.env_id), config.max_steps, 1, table, None)
    if mean != -13:
        raise ExerciseError(f"after {config.n_training_episodes} episodes the greedy policy scores "
                            f"{mean}, not -13: check the update and the epsilon schedule")
    _passed("train", f"{config.n_training_episodes} episodes, greedy reward -13")


def check_evaluate_agent(fn):
    """evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed) against the package's."""
    cliff = make_env("CliffWalking-v1")
    safe = np.zeros((48, 4))
    safe[36, 0], safe[24:35, 1], safe[35, 2] = 1, 1, 1
    falls = np.zeros((48, 4))
    falls[36, 1] = 1
    lake = make_env("FrozenLake-v1")
    lake_q = np.random.default_rng(0).random((16, 4))
    seeds = list(range(100, 130))
    cases = [((cliff, 99, 3, safe, []), "the 13-step path"),
             ((cliff, 25, 2, falls, []), "a policy that walks into the cliff forever"),
             ((lake, 100, 30, lake_q, seeds), "FrozenLake with 30 seeds")]
    for args, what in cases:
        got = _call(fn, *args)
        want = evaluation.evaluate_agent(*args)
        if not (isinstance(got, tuple) and len(got) == 2):
            raise ExerciseError(f"return a pair (mean_reward, std_reward), got {got!r}")
        if np.allclose(got, want):
            continue
        if what.startswith("a policy") and got[0] > want[0]:
            raise ExerciseError("stop each episode after max_steps steps")
        if what.startswith("the 13") and got[0] < -13:
            raise ExerciseError("stop an episode when terminated or truncated, and act greedily")
        if what.startswith("FrozenLake") and np.isclose(got[0], want[0]):
            raise ExerciseError("the mean is right but the spread is not: use np.std(rewards)")
        raise ExerciseError(f"on {what} expected {want}, got {got} (greedy actions, "
                            "env.reset(seed=seed[episode]) when seeds are given)")
    _passed("evaluate_agent")
