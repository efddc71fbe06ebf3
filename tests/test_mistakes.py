"""One test per named mistake: a wrong answer, written as a learner might, gets the catalogue's message.

The last tests check that every message of the catalogue is asserted here at least once.
"""

import math
import random
import warnings
from pathlib import Path

import numpy as np
import pytest

from qlearn_helpers import Config, decay_epsilon, epsilon_greedy, initialize_q_table
from qlearn_helpers.grading import ExerciseError, mistakes
from qlearn_helpers.grading import probes as watch
from qlearn_helpers.grading.checks import (
    check_decay_epsilon,
    check_double_q_learning_update,
    check_epsilon_greedy,
    check_evaluate_agent,
    check_initialize_q_table,
    check_q_learning_update,
    check_sarsa_update,
    check_train,
)

CASES = []


def mistake(check, message, *extra):
    """Register fn as a wrong answer that check must reject with message."""
    def register(fn):
        CASES.append(pytest.param(check, fn, extra, message, id=f"{check.__name__}-{fn.__name__}"))
        return fn
    return register


# --- exercise 2: initialize_q_table --------------------------------------------------------------

@mistake(check_initialize_q_table, "the shape is transposed")
def transposed(s, a):
    return np.zeros((a, s))


@mistake(check_initialize_q_table, "every entry must start at 0")
def ones(s, a):
    return np.ones((s, a))


@mistake(check_initialize_q_table, "return a numpy array (np.zeros), not list")
def list_of_lists(s, a):
    return [[0.0] * a for _ in range(s)]


@mistake(check_initialize_q_table, "use floats (np.zeros does)")
def integers(s, a):
    return np.zeros((s, a), dtype=int)


@mistake(check_initialize_q_table, "use state_space and action_space, not fixed numbers")
def fixed_size(s, a):
    return np.zeros((48, 4))


@mistake(check_initialize_q_table, "that is one long row")
def flat(s, a):
    return np.zeros(s * a)


@mistake(check_initialize_q_table, "np.zeros takes the shape as one tuple")
def two_arguments(s, a):
    return np.zeros(s, a)


# --- exercise 3a: epsilon_greedy -------------------------------------------------------------------

def explore_then(greedy):
    def fn(q, s, e, rng):
        if rng.random() < e:
            return int(rng.integers(q.shape[1]))
        return greedy(q, s)
    return fn


for name, greedy in [("argmin", lambda q, s: int(np.argmin(q[s]))),
                     ("flat_argmax", lambda q, s: int(np.argmax(q))),
                     ("axis_0", lambda q, s: int(np.argmax(q, axis=0)[s])),
                     ("max_value", lambda q, s: np.max(q[s])),
                     ("action_0", lambda q, s: 0)]:
    message = next(m for m, _ in mistakes.GREEDY if m.startswith(
        {"argmin": "you picked the worst", "flat_argmax": "np.argmax(Qtable) searches",
         "axis_0": "argmax over the wrong axis", "max_value": "you returned the best value",
         "action_0": "your code gives action 0"}[name]))
    fn = explore_then(greedy)
    fn.__name__ = name
    mistake(check_epsilon_greedy, message)(fn)


@mistake(check_epsilon_greedy, mistakes.INVERTED)
def explores_when_above(q, s, e, rng):
    if rng.random() > e:
        return int(rng.integers(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.INVERTED)
def one_minus_epsilon(q, s, e, rng):
    if rng.random() < 1 - e:
        return int(rng.integers(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.NEVER_EXPLORES)
def never_explores(q, s, e, rng):
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.ALWAYS_EXPLORES)
def always_explores(q, s, e, rng):
    return int(rng.integers(q.shape[1]))


@mistake(check_epsilon_greedy, "your code explores with probability 0.5 x epsilon: epsilon is "
                               "already the probability")
def half_epsilon(q, s, e, rng):
    if rng.random() < e / 2:
        return int(rng.integers(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.GLOBAL_RANDOM)
def numpy_global(q, s, e, rng):
    if np.random.random() < e:
        return int(np.random.randint(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.GLOBAL_RANDOM)
def python_random(q, s, e, rng):
    if random.random() < e:
        return random.randrange(q.shape[1])
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, mistakes.OTHER_GENERATOR)
def own_generator(q, s, e, rng):
    mine = np.random.default_rng()
    if rng.random() < e:
        return int(mine.integers(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, "every action can come up, the greedy one too")
def excludes_greedy(q, s, e, rng):
    best = int(np.argmax(q[s]))
    if rng.random() < e:
        return int(rng.choice([a for a in range(q.shape[1]) if a != best]))
    return best


@mistake(check_epsilon_greedy, "len(Qtable) is the number of states")
def len_of_table(q, s, e, rng):
    if rng.random() < e:
        return int(rng.integers(len(q)))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, "never picks the last action")
def one_action_short(q, s, e, rng):
    if rng.random() < e:
        return int(rng.integers(q.shape[1] - 1))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, "never picks action 0")
def from_one(q, s, e, rng):
    if rng.random() < e:
        return int(rng.integers(1, q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, "but this table has")
def four_actions(q, s, e, rng):
    if rng.random() < e:
        return int(rng.integers(4))
    return int(np.argmax(q[s]))


@mistake(check_epsilon_greedy, "epsilon_greedy changed the Q-table")
def writes_the_table(q, s, e, rng):
    q[s] = 0
    return explore_then(lambda q, s: int(np.argmax(q[s])))(q, s, e, rng)


@mistake(check_epsilon_greedy, "the checker could not tell when your code explores")
def explores_on_another_coin(q, s, e, rng):
    explore = rng.random() < e
    if rng.random() < 0.5 and explore:
        return int(rng.integers(q.shape[1]))
    return int(np.argmax(q[s]))


# --- exercise 3b: decay_epsilon ----------------------------------------------------------------

for name, formula, start in [
        ("grows", lambda e, lo, hi, r: lo + (hi - lo) * math.exp(r * e), "epsilon grows"),
        ("swapped", lambda e, lo, hi, r: hi + (lo - hi) * math.exp(-r * e),
         "min_epsilon and max_epsilon are swapped"),
        ("no_floor", lambda e, lo, hi, r: hi * math.exp(-r * e), "forgot the floor"),
        ("no_min_added", lambda e, lo, hi, r: (hi - lo) * math.exp(-r * e), "forgot to add min_epsilon"),
        ("times_max", lambda e, lo, hi, r: lo + hi * math.exp(-r * e), "multiply the exponential"),
        ("clipped", lambda e, lo, hi, r: max(lo, hi * np.exp(-r * e)), "that floors epsilon by clipping"),
        ("linear", lambda e, lo, hi, r: lo + (hi - lo) * max(0, 1 - r * e), "that is a linear decay"),
        ("linear_steps", lambda e, lo, hi, r: max(lo, hi - r * e), "that is a linear decay"),
        ("geometric", lambda e, lo, hi, r: lo + (hi - lo) * (1 - r) ** e, "that is a geometric decay"),
        ("one_ahead", lambda e, lo, hi, r: lo + (hi - lo) * math.exp(-r * (e + 1)),
         "off by one episode: the first episode"),
        ("one_behind", lambda e, lo, hi, r: lo + (hi - lo) * math.exp(-r * (e - 1)),
         "off by one episode: use exp"),
]:
    formula.__name__ = name
    mistake(check_decay_epsilon, next(m for m, _ in mistakes.DECAY if m.startswith(start)))(formula)


@mistake(check_decay_epsilon, "return epsilon for this episode as one number (a float); got a "
                              "NoneType, None (nothing: is `return` missing?)")
def prints_instead(e, lo, hi, r):
    print(lo + (hi - lo) * math.exp(-r * e))


@mistake(check_decay_epsilon, "should be")
def wrong_constant(e, lo, hi, r):
    return lo + (hi - lo) * math.exp(-r * e) + 0.001 * (e > 0)


@mistake(check_decay_epsilon, "at episode 0 epsilon must be max_epsilon")
def starts_low(e, lo, hi, r):
    return lo + (hi - lo) * math.exp(-r * e) if e else lo


@mistake(check_initialize_q_table, "run the cells above this one first")
def uses_a_name_not_yet_defined(s, a):
    return np.zeros((s, a)) + offset  # noqa: F821


# --- exercises 5a and 6: the update rules -------------------------------------------------------

def q_update(target=None, *, new=None, returns=None, write=True):
    """A learner's q_learning_update with one part written differently."""
    def fn(Qtable, state, action, reward, new_state, terminated, learning_rate, discount_factor):
        old = Qtable[state, action]
        if target:
            t = target(Qtable, state, action, reward, new_state, terminated, discount_factor)
        else:
            t = reward if terminated else reward + discount_factor * np.max(Qtable[new_state])
        td_error = t - old
        value = new(old, t, learning_rate) if new else old + learning_rate * td_error
        if write:
            Qtable[state, action] = value
        return returns(td_error, value, t, learning_rate, Qtable, state, action) if returns else td_error
    return fn


def general(name):
    return next(m for m, _ in mistakes.Q_LEARNING if m.startswith(name))


Q_MISTAKES = {
    "bootstraps_at_the_end": (general("when terminated is True"),
                              q_update(lambda q, s, a, r, s2, d, g: r + g * np.max(q[s2]))),
    "terminal_test_inverted": (general("the terminal test is the wrong way"),
                               q_update(lambda q, s, a, r, s2, d, g: r + g * np.max(q[s2]) if d else r)),
    "wrong_sign": (general("the TD error has the wrong sign"),
                   q_update(new=lambda old, t, lr: old - lr * (t - old))),
    "no_learning_rate": (general("forgot the learning rate"), q_update(new=lambda old, t, lr: t)),
    "drops_old_value": (general("you dropped the old value"), q_update(new=lambda old, t, lr: lr * t)),
    "writes_the_td_error": (general("you wrote the TD error into the table"),
                            q_update(new=lambda old, t, lr: t - old)),
    "forgets_to_subtract": (general("the TD error subtracts the old value"),
                            q_update(new=lambda old, t, lr: old + lr * t, returns=lambda td, v, t, *_: t)),
    "no_discount": (general("forgot the discount"),
                    q_update(lambda q, s, a, r, s2, d, g: r if d else r + np.max(q[s2]))),
    "discounts_reward": (general("discount only the future"),
                         q_update(lambda q, s, a, r, s2, d, g: g * r if d else g * (r + np.max(q[s2])))),
    "no_reward": (general("forgot the reward"),
                  q_update(lambda q, s, a, r, s2, d, g: 0.0 if d else g * np.max(q[s2]))),
    "returns_new_value": (general("you returned the new value"),
                          q_update(write=False, returns=lambda td, v, *_: v)),
    "not_in_place": (general("Qtable did not change"), q_update(write=False)),
    "writes_row": (general("you wrote into the whole row"),
                   q_update(write=False, returns=lambda td, v, t, lr, q, s, a: (q.__setitem__(s, v), td)[1])),
    "writes_new_state": (general("you changed Qtable[new_state, action]"), None),
    "returns_value_after_writing": (general("return the TD error (target - old"),
                                    q_update(returns=lambda td, v, *_: v)),
    "returns_target": (general("return the TD error, not the target"),
                       q_update(returns=lambda td, v, t, *_: t)),
    "returns_lr_td": (general("return the TD error itself"),
                      q_update(returns=lambda td, v, t, lr, *_: lr * td)),
    "returns_nothing": (general("return the TD error: your function returns nothing"),
                        q_update(returns=lambda *_: None)),
    "td_after_update": (general("compute the TD error before"),
                        q_update(returns=lambda td, v, t, lr, q, s, a: t - q[s, a])),
    "same_action": (general("Q(s', a) values the next state"),
                    q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * q[s2, a])),
    "mean": (general("that is the mean of the next state's values: Q-learning"),
             q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * np.mean(q[s2]))),
    "min": (general("used min instead of max"),
            q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * np.min(q[s2]))),
    "current_state": (general("you valued the current state"),
                      q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * np.max(q[s]))),
    "whole_table": (general("np.max(Qtable) is the largest value"),
                    q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * np.max(q))),
    "argmax_value": (general("np.argmax gives the best action's number"),
                     q_update(lambda q, s, a, r, s2, d, g: r if d else r + g * np.argmax(q[s2]))),
}


def writes_new_state(Qtable, state, action, reward, new_state, terminated, learning_rate, discount_factor):
    target = reward if terminated else reward + discount_factor * np.max(Qtable[new_state])
    td_error = target - Qtable[state, action]
    Qtable[new_state, action] = Qtable[state, action] + learning_rate * td_error
    return td_error


Q_MISTAKES["writes_new_state"] = (Q_MISTAKES["writes_new_state"][0], writes_new_state)
for name, (message, fn) in Q_MISTAKES.items():
    fn.__name__ = name
    mistake(check_q_learning_update, message)(fn)


@mistake(check_q_learning_update, "only Qtable[state, action] may change")
def also_writes_the_next_cell(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    target = reward if terminated else reward + gamma * np.max(Qtable[new_state])
    td_error = target - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    Qtable[new_state, np.argmax(Qtable[new_state])] += 0.1
    return td_error


@mistake(check_q_learning_update, "should become")
def off_by_a_bit(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    target = reward if terminated else reward + gamma * np.max(Qtable[new_state])
    td_error = target - Qtable[state, action]
    Qtable[state, action] += lr * td_error + 0.001
    return td_error


def sarsa(future):
    def fn(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma):
        ahead = future(Qtable, state, action, new_state, new_action)
        target = reward if terminated else reward + gamma * ahead
        td_error = target - Qtable[state, action]
        Qtable[state, action] += lr * td_error
        return td_error
    return fn


def sarsa_bootstraps(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma):
    td_error = reward + gamma * Qtable[new_state, new_action] - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    return td_error


for name, start, fn in [
        ("sarsa_bootstraps_at_the_end", "when terminated is True", sarsa_bootstraps),
        ("q_learning_target", "that is Q-learning's target", sarsa(lambda q, s, a, s2, a2: np.max(q[s2]))),
        ("old_action", "Qtable[new_state, action] uses the old action",
         sarsa(lambda q, s, a, s2, a2: q[s2, a])),
        ("current_row", "Qtable[state, new_action]", sarsa(lambda q, s, a, s2, a2: q[s, a2])),
        ("mean_of_next", "that is the mean of the next state's values (Expected",
         sarsa(lambda q, s, a, s2, a2: np.mean(q[s2])))]:
    fn.__name__ = name
    mistake(check_sarsa_update, next(m for m, _ in mistakes.SARSA if m.startswith(start)))(fn)


def double(target=None, *, write="a", old_from="a", returns="td"):
    """A learner's double_q_learning_update with one part written differently."""
    def fn(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
        if target:
            t = target(Qtable_a, Qtable_b, new_state)
        else:
            t = Qtable_b[new_state, np.argmax(Qtable_a[new_state])]
        t = reward + (0.0 if terminated else gamma * t)
        old = (Qtable_a if old_from == "a" else Qtable_b)[state, action]
        td_error = t - old
        new = Qtable_a[state, action] + lr * td_error
        if write == "a":
            Qtable_a[state, action] = new
        elif write == "b":
            Qtable_b[state, action] += lr * (t - Qtable_b[state, action])
        return td_error if returns == "td" else new
    return fn


def double_bootstraps_at_the_end(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    td_error = reward + gamma * Qtable_b[new_state, np.argmax(Qtable_a[new_state])] - Qtable_a[state, action]
    Qtable_a[state, action] += lr * td_error
    return td_error


def double_wrong_sign(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    future = 0.0 if terminated else Qtable_b[new_state, np.argmax(Qtable_a[new_state])]
    td_error = reward + gamma * future - Qtable_a[state, action]
    Qtable_a[state, action] -= lr * td_error
    return td_error


def double_no_learning_rate(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    future = 0.0 if terminated else Qtable_b[new_state, np.argmax(Qtable_a[new_state])]
    td_error = reward + gamma * future - Qtable_a[state, action]
    Qtable_a[state, action] += td_error
    return td_error


def double_message(start):
    return next(m for m, _ in mistakes.DOUBLE_Q_LEARNING if m.startswith(start))


for name, start, fn in [
        ("same_table", "you valued the action with the table that chose it",
         double(lambda qa, qb, s2: qa[s2, np.argmax(qa[s2])])),
        ("argmax_from_b", "the action came from Qtable_b's argmax",
         double(lambda qa, qb, s2: np.max(qb[s2]))),
        ("roles_swapped", "the roles are swapped", double(lambda qa, qb, s2: qa[s2, np.argmax(qb[s2])])),
        ("argmax_of_the_sum", "the next action comes from Qtable_a alone",
         double(lambda qa, qb, s2: qb[s2, np.argmax(qa[s2] + qb[s2])])),
        ("mean_of_the_tables", "that values the next state with the mean",
         double(lambda qa, qb, s2: np.max((qa[s2] + qb[s2]) / 2))),
        ("double_bootstraps_at_the_end",
         "when terminated is True there is no next state: the target is the reward alone",
         double_bootstraps_at_the_end),
        ("double_wrong_sign", "the TD error has the wrong sign: it is target - Qtable_a", double_wrong_sign),
        ("double_no_learning_rate", "forgot the learning rate: move Qtable_a", double_no_learning_rate),
        ("old_value_from_b", "the TD error subtracts Qtable_a[state, action]", double(old_from="b")),
        ("updates_b", "you updated Qtable_b", double(write="b")),
        ("returns_new_value_unwritten", "you returned the new value: write it into Qtable_a",
         double(write=None, returns="new")),
        ("not_in_place", "Qtable_a did not change", double(write=None)),
        ("returns_new_value", "return the TD error (target - old Qtable_a", double(returns="new"))]:
    fn.__name__ = name
    mistake(check_double_q_learning_update, double_message(start))(fn)


# --- exercise 6: evaluate_agent ----------------------------------------------------------------

def evaluation(*, reset=lambda env, seed, i: env.reset(seed=seed[i]) if seed else env.reset(),
               act=lambda q, s: int(np.argmax(q[s])), steps=lambda m: m,
               stop=lambda term, trunc: term or trunc,
               summary=lambda totals, rewards: (float(np.mean(totals)), float(np.std(totals))),
               carry_total=False, move=True):
    """A learner's evaluate_agent with one part written differently."""
    def fn(env, max_steps, n_eval_episodes, Qtable, seed):
        totals, rewards, total = [], [], 0
        for episode in range(n_eval_episodes):
            state, info = reset(env, seed, episode)
            start = state
            total = total if carry_total else 0
            for step in range(steps(max_steps)):
                new_state, reward, terminated, truncated, info = env.step(act(Qtable, state))
                state = new_state if move else start
                total += reward
                rewards.append(reward)
                if stop(terminated, truncated):
                    break
            totals.append(total)
        return summary(totals, rewards)
    return fn


def evaluation_message(start):
    return next(m for m, _ in mistakes.EVALUATION if m.startswith(start))


EVALUATION_MISTAKES = {
    "no_cap": (watch.NO_CAP.split("{")[0], None),
    "no_break": ("you kept calling env.step after the episode had ended",
                 evaluation(stop=lambda term, trunc: False)),
    "break_on_terminated_only": ("you kept calling env.step after the episode had ended (truncated)",
                                 evaluation(stop=lambda term, trunc: term)),
    "one_reset": (watch.ONE_RESET.split("{")[0], None),
    "resets_every_step": ("env.reset() was called more than once per episode", None),
    "ignores_the_seeds": ("you ignored the seed list", evaluation(reset=lambda env, seed, i: env.reset())),
    "first_seed_only": ("only the first reset was seeded",
                        evaluation(reset=lambda env, seed, i: env.reset(
                            seed=seed[0] if seed and i == 0 else None))),
    "always_seed_0": ("every episode was reset with seed[0]",
                      evaluation(reset=lambda env, seed, i: env.reset(seed=seed[0] if seed else None))),
    "seed_off_by_one": ("off by one: episode 0 is reset with seed[0]",
                        evaluation(reset=lambda env, seed, i: env.reset(seed=seed[i + 1] if seed else None))),
    "seeds_the_empty_list": ("with an empty seed list, reset without a seed",
                             evaluation(reset=lambda env, seed, i: env.reset(seed=seed[i] if seed else 0))),
    "index_into_empty_list": ("with an empty seed list, reset without a seed",
                              evaluation(reset=lambda env, seed, i: env.reset(seed=seed[i]))),
    "passes_the_list": ("not the list", evaluation(reset=lambda env, seed, i: env.reset(seed=seed or None))),
    "argmin": (next(m for m, _ in mistakes.GREEDY if m.startswith("you picked the worst")),
               evaluation(act=lambda q, s: int(np.argmin(q[s])))),
    "flat_argmax": ("np.argmax(Qtable) gives a flat index", evaluation(act=lambda q, s: int(np.argmax(q)))),
    "explores": ("when evaluating, do not explore", None),
    "never_moves_on": (mistakes.STALE_STATE, evaluation(move=False)),
    "stops_one_early": ("stopped after", evaluation(steps=lambda m: m - 1)),
    "total_not_reset": (evaluation_message("the episode's total is not reset"), evaluation(carry_total=True)),
    "variance": (evaluation_message("that is the variance"),
                 evaluation(summary=lambda t, r: (np.mean(t), np.var(t)))),
    "ddof_1": (evaluation_message("np.std(rewards) (ddof=0"),
               evaluation(summary=lambda t, r: (np.mean(t), np.std(t, ddof=1)))),
    "swapped": (evaluation_message("return (mean_reward, std_reward), in this order"),
                evaluation(summary=lambda t, r: (np.std(t), np.mean(t)))),
    "sum": (evaluation_message("return the mean of the episode totals"),
            evaluation(summary=lambda t, r: (np.sum(t), np.std(t)))),
    "last_episode_only": (evaluation_message("only the last episode"),
                          evaluation(summary=lambda t, r: (np.mean(t[-1:]), np.std(t[-1:])))),
    "step_rewards": (evaluation_message("you averaged the rewards of single steps"),
                     evaluation(summary=lambda t, r: (np.mean(r), np.std(r)))),
    "one_number": ("return a pair (mean_reward, std_reward)",
                   evaluation(summary=lambda t, r: float(np.mean(t)))),
    "samples_actions": ("env.action_space.sample() takes a random action", None),
}


def no_cap(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    for episode in range(n_eval_episodes):
        state, info = env.reset(seed=seed[episode]) if seed else env.reset()
        terminated = truncated = False
        total = 0
        while not (terminated or truncated):  # the article's loop: no max_steps
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total += reward
        totals.append(total)
    return float(np.mean(totals)), float(np.std(totals))


def one_reset(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    state, info = env.reset(seed=seed[0]) if seed else env.reset()
    for episode in range(n_eval_episodes):
        total = 0
        for step in range(max_steps):
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total += reward
            if terminated or truncated:
                break
        totals.append(total)
    return float(np.mean(totals)), float(np.std(totals))


def resets_every_step(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    for episode in range(n_eval_episodes):
        total = 0
        for step in range(max_steps):
            state, info = env.reset()
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total += reward
            if terminated or truncated:
                break
        totals.append(total)
    return float(np.mean(totals)), float(np.std(totals))


def samples_actions(env, max_steps, n_eval_episodes, Qtable, seed):
    act = lambda q, s: int(env.action_space.sample())  # noqa: E731
    return evaluation(act=act)(env, max_steps, n_eval_episodes, Qtable, seed)


def explores(env, max_steps, n_eval_episodes, Qtable, seed):
    rng = np.random.default_rng(0)
    act = lambda q, s: epsilon_greedy(q, s, 0.3, rng)  # noqa: E731
    return evaluation(act=act)(env, max_steps, n_eval_episodes, Qtable, seed)


for name, (message, fn) in EVALUATION_MISTAKES.items():
    fn = fn or globals()[name]
    fn.__name__ = name
    mistake(check_evaluate_agent, message)(fn)


# --- found by the audit: wrong answers that once passed, and mistakes once misnamed -------------

_shared = {}


@mistake(check_initialize_q_table, "the table is read-only (np.broadcast_to")
def read_only(s, a):
    return np.broadcast_to(0.0, (s, a))


@mistake(check_initialize_q_table, "use float64 (np.zeros' default), not float16")
def half_precision(s, a):
    return np.zeros((s, a), dtype=np.float16)


@mistake(check_initialize_q_table, "return a plain numpy array, np.zeros((state_space, action_space)), "
                                   "not a matrix")
def matrix(s, a):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        return np.asmatrix(np.zeros((s, a)))


@mistake(check_initialize_q_table, "two calls returned the same table")
def shared_between_calls(s, a):
    return _shared.setdefault((s, a), np.zeros((s, a)))


def _decay(e, lo, hi, r):
    return lo + (hi - lo) * math.exp(-r * e)


for name, fn, kind in [("trailing_comma", lambda *c: (_decay(*c),), "a tuple, (1.0,) (a trailing comma"),
                       ("one_element_array", lambda *c: np.array([_decay(*c)]), "a ndarray, array([1.])"),
                       ("as_text", lambda *c: str(_decay(*c)), "a str, '1.0'"),
                       ("a_comparison", lambda *c: _decay(*c) > 0, "a bool, True")]:
    fn.__name__ = name
    mistake(check_decay_epsilon, f"return epsilon for this episode as one number (a float); got {kind}")(fn)


@mistake(check_decay_epsilon, "(a float32: compute in float64")
def single_precision_decay(e, lo, hi, r):
    return np.float32(lo) + np.float32(hi - lo) * np.exp(np.float32(-r * e))


@mistake(check_q_learning_update, "return the TD error as one number (a float); got a tuple")
def td_with_a_trailing_comma(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    td_error = reward + gamma * np.max(Qtable[new_state]) * (not terminated) - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    return td_error,


@mistake(check_q_learning_update, "return the TD error as one number (a float); got a ndarray")
def td_as_an_array(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    future = Qtable[new_state].max(keepdims=True) * (not terminated)
    td_error = reward + gamma * future - Qtable[state, action]
    Qtable[state, action] += lr * td_error[0]
    return td_error


@mistake(check_q_learning_update, general("read the next state's value before"))
def split_update(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    old = Qtable[state, action]
    Qtable[state, action] += lr * (reward - Qtable[state, action])
    Qtable[state, action] += lr * gamma * np.max(Qtable[new_state]) * (not terminated)
    return reward + gamma * np.max(Qtable[new_state]) * (not terminated) - old


@mistake(check_q_learning_update, general("the best next action may be the one just taken"))
def max_without_the_action(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    future = 0 if terminated else np.max(np.delete(Qtable[new_state], action))
    td_error = reward + gamma * future - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    return td_error


@mistake(check_q_learning_update, general("new_state == state does not end the episode"))
def self_loop_as_terminal(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    future = 0 if (terminated or new_state == state) else np.max(Qtable[new_state])
    td_error = reward + gamma * future - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    return td_error


@mistake(check_q_learning_update, general("when terminated is True the target is the reward alone, not 0"))
def no_reward_at_the_end(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    target = 0.0 if terminated else reward + gamma * np.max(Qtable[new_state])
    td_error = target - Qtable[state, action]
    Qtable[state, action] += lr * td_error
    return td_error


@mistake(check_q_learning_update, "should become 1.38169638, got 1.38169637 (your TD error is a float32")
def single_precision_td(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    target = reward + gamma * np.max(Qtable[new_state]) * (not terminated)
    td_error = np.float32(target - Qtable[state, action])
    Qtable[state, action] += lr * td_error
    return td_error


def sarsa_with_terminal(terminal):
    """A learner's sarsa_update whose terminal case is written as the catalogue's variant."""
    def fn(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma):
        case = dict(state=state, action=action, reward=reward, new_state=new_state,
                    new_action=new_action, terminated=terminated, learning_rate=lr, discount_factor=gamma)
        return mistakes.td_update(Qtable, case, future=lambda q, c: q[c["new_state"], c["new_action"]],
                                  terminal=terminal)
    return fn


for name, start, terminal in [
        ("sarsa_self_loop_as_terminal", "new_state == state does not end the episode", "self_loop"),
        ("sarsa_no_reward_at_the_end", "when terminated is True the target is the reward alone, not 0",
         "zero")]:
    fn = sarsa_with_terminal(terminal)
    fn.__name__ = name
    mistake(check_sarsa_update, next(m for m, _ in mistakes.SARSA if m.startswith(start)))(fn)


@mistake(check_double_q_learning_update, "you took the smaller of Qtable_a's and Qtable_b's values")
def clipped_double(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    best = np.argmax(Qtable_a[new_state])
    future = 0.0 if terminated else min(Qtable_a[new_state, best], Qtable_b[new_state, best])
    td_error = reward + gamma * future - Qtable_a[state, action]
    Qtable_a[state, action] += lr * td_error
    return td_error


@mistake(check_double_q_learning_update, "your code changed Qtable_b (cells")
def updates_both_tables(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    future = 0.0 if terminated else Qtable_b[new_state, np.argmax(Qtable_a[new_state])]
    td_error = reward + gamma * future - Qtable_a[state, action]
    Qtable_a[state, action] += lr * td_error
    Qtable_b[state, action] += lr * td_error
    return td_error


_module_rng = np.random.default_rng(0)


@mistake(check_epsilon_greedy, mistakes.OTHER_GENERATOR)
def module_level_generator(q, s, e, rng):
    if _module_rng.random() < e:
        return int(_module_rng.integers(q.shape[1]))
    return int(np.argmax(q[s]))


@mistake(check_evaluate_agent, "episode 0 took 26 steps, one more than max_steps=25: the step loop "
                               "is off by one")
def one_step_too_many(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    for episode in range(n_eval_episodes):
        state, info = env.reset(seed=seed[episode]) if seed else env.reset()
        total = 0.0
        for step in range(max_steps + 1):
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total += reward
            if terminated or truncated:
                break
        totals.append(total)
    return np.mean(totals), np.std(totals)


# --- exercise 5b: the training loop -------------------------------------------------------------

def training(*, epsilon=lambda c, episode: decay_epsilon(episode, c.min_epsilon, c.max_epsilon, c.decay_rate),
             choose=lambda q, s, e, rng, env: epsilon_greedy(q, s, e, rng), flag=lambda term, trunc: term,
             stop=lambda term, trunc: term or trunc, update_first=True, move=True, lr=None, gamma=None,
             reset=lambda env, c, episode: env.reset(seed=c.seed if episode == 0 else None),
             table_per_episode=False, update=None):
    """A learner's train with one part written differently."""
    def fn(env, config, rng):
        from qlearn_helpers import q_learning_update

        learn = update or q_learning_update
        Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
        for episode in range(config.n_training_episodes):
            if table_per_episode:
                Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
            eps = epsilon(config, episode)
            state, info = reset(env, config, episode)
            start = state
            for step in range(config.max_steps):
                action = choose(Qtable, state, eps, rng, env)
                new_state, reward, terminated, truncated, info = env.step(action)
                if not update_first and stop(terminated, truncated):
                    break
                learn(Qtable, state, action, reward, new_state, flag(terminated, truncated),
                      config.learning_rate if lr is None else lr,
                      config.discount_factor if gamma is None else gamma)
                state = new_state if move else start
                if stop(terminated, truncated):
                    break
        return Qtable
    return fn


def wrong_sign_update(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    target = reward if terminated else reward + gamma * np.max(Qtable[new_state])
    td_error = target - Qtable[state, action]
    Qtable[state, action] -= lr * td_error
    return td_error


def swapped_states(env, config, rng):
    from qlearn_helpers import q_learning_update

    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    for episode in range(config.n_training_episodes):
        eps = decay_epsilon(episode, config.min_epsilon, config.max_epsilon, config.decay_rate)
        state, info = env.reset()
        for step in range(config.max_steps):
            action = epsilon_greedy(Qtable, state, eps, rng)
            new_state, reward, terminated, truncated, info = env.step(action)
            q_learning_update(Qtable, new_state, action, reward, state, terminated,
                              config.learning_rate, config.discount_factor)
            state = new_state
            if terminated or truncated:
                break
    return Qtable


def loop_message(name):
    return mistakes.LOOP[name]


def decay_message(start):
    return next(m for m, _ in mistakes.DECAY if m.startswith(start))


def inline_greedy(greedy):
    def choose(q, s, e, rng, env):
        return int(rng.integers(q.shape[1])) if rng.random() < e else greedy(q, s)
    return choose


def swapped_settings(env, config, rng):
    fn = training(lr=config.discount_factor, gamma=config.learning_rate)
    return fn(env, config, rng)


def one_reset_training(env, config, rng):
    from qlearn_helpers import q_learning_update

    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    state, info = env.reset()
    for episode in range(config.n_training_episodes):
        eps = decay_epsilon(episode, config.min_epsilon, config.max_epsilon, config.decay_rate)
        for step in range(config.max_steps):
            action = epsilon_greedy(Qtable, state, eps, rng)
            new_state, reward, terminated, truncated, info = env.step(action)
            q_learning_update(Qtable, state, action, reward, new_state, terminated,
                              config.learning_rate, config.discount_factor)
            state = new_state
            if terminated or truncated:
                break
    return Qtable


def no_cap_training(env, config, rng):
    from qlearn_helpers import q_learning_update

    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    for episode in range(config.n_training_episodes):
        eps = decay_epsilon(episode, config.min_epsilon, config.max_epsilon, config.decay_rate)
        state, info = env.reset()
        terminated = truncated = False
        while not (terminated or truncated):
            action = epsilon_greedy(Qtable, state, eps, rng)
            new_state, reward, terminated, truncated, info = env.step(action)
            q_learning_update(Qtable, state, action, reward, new_state, terminated,
                              config.learning_rate, config.discount_factor)
            state = new_state
    return Qtable


def reset_in_step_loop(env, config, rng):
    from qlearn_helpers import q_learning_update

    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    for episode in range(config.n_training_episodes):
        eps = decay_epsilon(episode, config.min_epsilon, config.max_epsilon, config.decay_rate)
        for step in range(config.max_steps):
            state, info = env.reset()
            action = epsilon_greedy(Qtable, state, eps, rng)
            new_state, reward, terminated, truncated, info = env.step(action)
            q_learning_update(Qtable, state, action, reward, new_state, terminated,
                              config.learning_rate, config.discount_factor)
            if terminated or truncated:
                break
    return Qtable


def epsilon_per_step(env, config, rng):
    steps = [0]

    def choose(q, s, e, rng, env):
        steps[0] += 1
        return epsilon_greedy(q, s, decay_epsilon(steps[0], config.min_epsilon, config.max_epsilon,
                                                  config.decay_rate), rng)
    return training(choose=choose)(env, config, rng)


def own_generator_in_the_loop(env, config, rng):
    rng = np.random.default_rng(config.seed)  # shadows the argument
    return training()(env, config, rng)


def steps_greedily_anyway(env, config, rng):
    def choose(q, s, e, rng, env):
        epsilon_greedy(q, s, e, rng)  # chosen, then forgotten
        return int(np.argmax(q[s]))
    return training(choose=choose)(env, config, rng)


def own_update_is_wrong(env, config, rng):
    return training(update=q_learning_update)(env, config, rng)


q_learning_update = wrong_sign_update  # the learner's own (wrong) rule, defined in the notebook


def returns_nothing(env, config, rng):
    training()(env, config, rng)


def makes_its_own_env(env, config, rng):
    from qlearn_helpers import make_env

    return training()(make_env(config.env_id), config, rng)


def drew_without_stepping(env, config, rng):
    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    for episode in range(config.n_training_episodes):
        state, info = env.reset()
        terminated = False
        while not terminated:  # forgot env.step: terminated never changes
            action = epsilon_greedy(Qtable, state, 0.5, rng)
    return Qtable


def old_step_api(env, config, rng):
    Qtable = initialize_q_table(env.observation_space.n, env.action_space.n)
    for episode in range(config.n_training_episodes):
        state, info = env.reset()
        for step in range(config.max_steps):
            action = epsilon_greedy(Qtable, state, 0.5, rng)
            new_state, reward, done, info = env.step(action)
    return Qtable


TRAINING_MISTAKES = {
    "bootstraps_on_truncation": (loop_message("terminated or truncated"),
                                 training(flag=lambda te, tr: te or tr)),
    "passes_truncated": (loop_message("truncated"), training(flag=lambda te, tr: tr)),
    "never_terminated": (loop_message("never terminated"), training(flag=lambda te, tr: False)),
    "never_moves_on": (loop_message("stale state"), training(move=False)),
    "breaks_before_learning": (loop_message("no last update"), training(update_first=False)),
    "table_per_episode": (loop_message("table per episode"), training(table_per_episode=True)),
    "fixed_settings": (loop_message("fixed settings"), training(lr=0.7, gamma=0.95)),
    "swapped_settings": (loop_message("swapped settings"), swapped_settings),
    "swapped_states": (loop_message("swapped states"), swapped_states),
    "never_updates": ("the Q-table is still all zeros", training(update=lambda *args: 0.0)),
    "no_break": ("you kept calling env.step after the episode had ended",
                 training(stop=lambda te, tr: False)),
    "break_on_terminated_only": (watch.NO_BREAK_TRUNCATED, training(stop=lambda te, tr: te)),
    "one_reset": (watch.ONE_RESET.split("{")[0], one_reset_training),
    "no_cap": (watch.NO_CAP.split("{")[0], no_cap_training),
    "reset_in_step_loop": (watch.TOO_MANY_RESETS.split("(")[0], reset_in_step_loop),
    "same_seed_every_episode": ("you reset with the same seed in every episode",
                                training(reset=lambda env, c, e: env.reset(seed=c.seed))),
    "never_explores": (mistakes.NEVER_EXPLORES, training(epsilon=lambda c, e: 0.0)),
    "always_explores": (mistakes.ALWAYS_EXPLORES, training(epsilon=lambda c, e: 1.0)),
    "explores_with_one_minus_epsilon": (mistakes.INVERTED, training(
        epsilon=lambda c, e: 1 - decay_epsilon(e, c.min_epsilon, c.max_epsilon, c.decay_rate))),
    "decay_one_episode_ahead": (decay_message("off by one episode: the first"), training(
        epsilon=lambda c, e: decay_epsilon(e + 1, c.min_epsilon, c.max_epsilon, c.decay_rate))),
    "no_floor": (decay_message("forgot the floor"),
                 training(epsilon=lambda c, e: c.max_epsilon * np.exp(-c.decay_rate * e))),
    "linear_decay": (decay_message("that is a linear decay"), training(
        epsilon=lambda c, e: max(c.min_epsilon, c.max_epsilon - c.decay_rate * e))),
    "epsilon_never_decays": (mistakes.CONSTANT_EPSILON, training(epsilon=lambda c, e: c.max_epsilon)),
    "epsilon_per_step": (mistakes.EPSILON_PER_STEP, epsilon_per_step),
    "article_schedule": (mistakes.HARD_CODED_SCHEDULE,
                         training(epsilon=lambda c, e: decay_epsilon(e, 0.05, 1.0, 0.0005))),
    "numpy_global": (mistakes.GLOBAL_RANDOM, training(
        choose=lambda q, s, e, rng, env: (int(np.random.randint(4)) if np.random.random() < e
                                          else int(np.argmax(q[s]))))),
    "action_space_sample": (mistakes.ACTION_SPACE_SAMPLE, training(
        choose=lambda q, s, e, rng, env: (int(env.action_space.sample()) if rng.random() < e
                                          else int(np.argmax(q[s]))))),
    "own_generator": (mistakes.OTHER_GENERATOR, own_generator_in_the_loop),
    "steps_greedily_anyway": (mistakes.IGNORED_ACTION, steps_greedily_anyway),
    "argmin_when_greedy": (next(m for m, _ in mistakes.GREEDY if m.startswith("you picked the worst")),
                           training(choose=inline_greedy(lambda q, s: int(np.argmin(q[s]))))),
    "returns_nothing": ("return the Q-table", returns_nothing),
    "makes_its_own_env": ("your loop never called env.step on the env it was given", makes_its_own_env),
    "drew_without_stepping": ("without calling env.step", drew_without_stepping),
    "old_step_api": ("env.step returns five values in Gymnasium", old_step_api),
}


SHORT = Config(n_training_episodes=40)
for name, (message, fn) in TRAINING_MISTAKES.items():
    fn.__name__ = name
    mistake(check_train, message, SHORT)(fn)


def own_floor(q, s, e, rng):
    e = max(e, 0.1)  # a floor of the learner's own
    return int(rng.integers(q.shape[1])) if rng.random() < e else int(np.argmax(q[s]))


def one_step_too_many_training(env, config, rng):
    return training()(env, config.replace(max_steps=config.max_steps + 1), rng)


AUDIT_TRAINING_MISTAKES = {
    "own_epsilon_floor": ("your loop never explored with an epsilon below 0.1, but the schedule goes "
                          "down to", training(choose=lambda q, s, e, rng, env: own_floor(q, s, e, rng))),
    "terminated_and_not_truncated": (loop_message("terminated and not truncated"),
                                     training(flag=lambda te, tr: te and not tr)),
    "step_loop_off_by_one": ("one more than max_steps", one_step_too_many_training),
}
for name, (message, fn) in AUDIT_TRAINING_MISTAKES.items():
    fn.__name__ = name
    mistake(check_train, message, SHORT)(fn)


# --- issue 19: holes once open, messages once naming another mistake -----------------------------

import functools  # noqa: E402 - kept with the cases that use it

import qlearn_helpers  # noqa: E402
from qlearn_helpers import tabular  # noqa: E402

for _name, _check in [("initialize_q_table", check_initialize_q_table),
                      ("epsilon_greedy", check_epsilon_greedy), ("decay_epsilon", check_decay_epsilon),
                      ("q_learning_update", check_q_learning_update),
                      ("sarsa_update", check_sarsa_update),
                      ("double_q_learning_update", check_double_q_learning_update),
                      ("evaluate_agent", check_evaluate_agent)]:
    _own = getattr(qlearn_helpers, _name)
    CASES.append(pytest.param(_check, _own, (), f"that is the course's own {_name}: write your own",
                              id=f"{_check.__name__}-the_course_s_own"))
CASES.append(pytest.param(check_decay_epsilon, functools.partial(qlearn_helpers.decay_epsilon), (),
                          "that is the course's own decay_epsilon: write your own", id="partial"))


@mistake(check_epsilon_greedy, "your epsilon_greedy calls the course's own epsilon_greedy: write your own")
def wraps_the_course_s(Qtable, state, epsilon, rng):
    return epsilon_greedy(Qtable, state, epsilon, rng)


@mistake(check_epsilon_greedy, "your epsilon_greedy calls the course's own epsilon_greedy: write your own")
def calls_it_through_the_package(Qtable, state, epsilon, rng):
    return qlearn_helpers.epsilon_greedy(Qtable, state, epsilon, rng)


@mistake(check_decay_epsilon, "your decay_epsilon calls the course's own decay_epsilon: write your own")
def patches_the_package_while_checked(episode, min_epsilon, max_epsilon, decay_rate):
    tabular.decay_epsilon = lambda *args: 0.5
    return 0.5


def exploring_evaluation(per_step):
    """An evaluate_agent that explores with epsilon 0.05, from a generator of its own."""
    def act(q, s, generators=[]):  # noqa: B006 - one generator per episode, kept between steps
        if per_step or not generators:
            generators[:] = [np.random.default_rng()]
        if generators[0].random() < 0.05:
            return int(generators[0].integers(q.shape[1]))
        return int(np.argmax(q[s]))
    return evaluation(act=act)


for _per_step in (False, True):
    _fn = exploring_evaluation(_per_step)
    _fn.__name__ = f"explores_{'per_step' if _per_step else 'per_episode'}"
    mistake(check_evaluate_agent, "when evaluating, do not explore: act greedily")(_fn)


def random_ties(choice):
    def act(q, s):
        return int(choice(np.flatnonzero(q[s] == q[s].max())))
    return evaluation(act=act)


TIE = "two actions tie for the best value and your code took"
mistake(check_evaluate_agent, TIE)(random_ties(np.random.choice))
mistake(check_evaluate_agent, TIE)(random_ties(lambda best: np.random.default_rng().choice(best)))


@mistake(check_epsilon_greedy, "your code explores with probability 0.01 x epsilon: epsilon is already "
                               "the probability, from 0 to 1")
def epsilon_as_a_percentage(Qtable, state, epsilon, rng):
    if rng.random() * 100 < epsilon:
        return int(rng.integers(Qtable.shape[1]))
    return int(np.argmax(Qtable[state]))


@mistake(check_epsilon_greedy, "your code explores with probability 0.71: it rounds epsilon (a "
                               "whole-number draw such as rng.integers(100) < int(epsilon * 100)")
def whole_percents(Qtable, state, epsilon, rng):
    if rng.integers(100) < int(epsilon * 100):
        return int(rng.integers(Qtable.shape[1]))
    return int(np.argmax(Qtable[state]))


@mistake(check_epsilon_greedy, "your code drew 10,000 random numbers for one action: does a loop in "
                               "epsilon_greedy never end?")
def draws_for_ever(Qtable, state, epsilon, rng):
    while rng.random() < 2:
        pass


@mistake(check_epsilon_greedy, "return one action as a whole number, not a 0-d array (array(")
def numpy_where(Qtable, state, epsilon, rng):
    return np.where(rng.random() < epsilon, rng.integers(Qtable.shape[1]), np.argmax(Qtable[state]))


@mistake(check_initialize_q_table, "use float64 (np.zeros' default), not float128: the course, numpy "
                                   "and Gymnasium compute in float64")
def long_floats(state_space, action_space):
    return np.zeros((state_space, action_space), dtype=np.longdouble)


@mistake(check_sarsa_update, "you tested new_state == state instead of terminated: the future is "
                             "dropped when the episode ends")
def ends_where_it_stays(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma):
    future = 0.0 if new_state == state else Qtable[new_state, new_action]
    td = reward + gamma * future - Qtable[state, action]
    Qtable[state, action] += lr * td
    return td


@mistake(check_q_learning_update, "the next state's value is multiplied by learning_rate: the discount "
                                  "is discount_factor")
def learning_rate_as_discount(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    td = reward + lr * (0.0 if terminated else np.max(Qtable[new_state])) - Qtable[state, action]
    Qtable[state, action] += lr * td
    return td


@mistake(check_double_q_learning_update, "the best next action is chosen in new_state: "
                                         "np.argmax(Qtable_a[new_state]), not in state")
def chooses_where_it_is(Qtable_a, Qtable_b, state, action, reward, new_state, terminated, lr, gamma):
    future = 0.0 if terminated else Qtable_b[new_state, np.argmax(Qtable_a[state])]
    td = reward + gamma * future - Qtable_a[state, action]
    Qtable_a[state, action] += lr * td
    return td


@mistake(check_evaluate_agent, "each episode's total keeps only its last reward: add every reward to it")
def keeps_the_last_reward(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    for episode in range(n_eval_episodes):
        state, info = env.reset(seed=seed[episode]) if seed else env.reset()
        total = 0
        for _ in range(max_steps):
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total = reward
            if terminated or truncated:
                break
        totals.append(total)
    return float(np.mean(totals)), float(np.std(totals))


@mistake(check_evaluate_agent, "return the mean and the standard deviation each as one number (a float); "
                               "got a str, '-13.0' (a string: return the number, not its text)")
def as_text(*args):
    mean, std = evaluation()(*args)
    return str(mean), str(std)


@mistake(check_evaluate_agent, "return a pair of numbers (mean_reward, std_reward); got an array of "
                               "shape (2, 1)")
def as_a_column(*args):
    return np.array(evaluation()(*args)).reshape(2, 1)


def moved_first(env, config, rng):
    moved = training(update=lambda q, s, a, r, s2, *rest: right_update(q, s2, a, r, s2, *rest))
    return moved(env, config, rng)


def updates_a_copy(env, config, rng):
    return training(update=lambda q, *rest: right_update(q.copy(), *rest))(env, config, rng)


def right_update(Qtable, state, action, reward, new_state, terminated, lr, gamma):
    td = reward + gamma * (0.0 if terminated else np.max(Qtable[new_state])) - Qtable[state, action]
    Qtable[state, action] += lr * td
    return td


mistake(check_train, loop_message("moved first"), SHORT)(moved_first)
mistake(check_train, "the Q-table is still all zeros: call q_learning_update at every step, on the "
                     "table you return itself (a copy", SHORT)(updates_a_copy)


def test_a_patched_package_does_not_change_the_reference(monkeypatch):
    monkeypatch.setattr(tabular, "decay_epsilon", lambda *args: 0.5)
    monkeypatch.setattr(tabular, "q_learning_update", lambda *args: 0.0)
    monkeypatch.setattr(qlearn_helpers.evaluation, "evaluate_agent", lambda *args: (0.0, 0.0))
    with pytest.raises(ExerciseError, match="at episode 0 epsilon must be max_epsilon"):
        check_decay_epsilon(lambda episode, lo, hi, rate: 0.5)
    with pytest.raises(ExerciseError, match="did not change"):
        check_q_learning_update(lambda *args: 0.0)


def exercise_5_with_an_update_that_forgets_the_terminal_case():
    """Exercise 5 as a learner runs it: the solution's own loop (solutions/05_training.py),
    calling the learner's update, which forgets the terminal case."""
    import jupytext

    solution = Path(__file__).resolve().parents[1] / "solutions" / "05_training.py"
    loop = next(c.source for c in jupytext.read(solution).cells
                if c.cell_type == "code" and c.source.startswith("def train("))
    return """
import numpy as np
from qlearn_helpers import decay_epsilon, epsilon_greedy, initialize_q_table

def q_learning_update(Qtable, state, action, reward, new_state, terminated, learning_rate,
                      discount_factor):
    td_error = reward + discount_factor * np.max(Qtable[new_state]) - Qtable[state, action]
    Qtable[state, action] += learning_rate * td_error
    return td_error
""" + loop


def test_a_right_loop_with_the_learner_s_wrong_update_loses_only_the_update_s_part(capsys):
    learner = {}
    exec(exercise_5_with_an_update_that_forgets_the_terminal_case(), learner)
    with pytest.raises(ExerciseError, match="when terminated is True there is no next state"):
        check_q_learning_update(learner["q_learning_update"])
    check_train(learner["train"], SHORT)
    assert capsys.readouterr().out.rstrip().endswith("the loop is right, but " + mistakes.OWN_UPDATE)
    check_train(own_update_is_wrong, SHORT)  # its q_learning_update is wrong_sign_update
    assert capsys.readouterr().out.rstrip().endswith("the loop is right, but " + mistakes.OWN_UPDATE)


def test_a_seed_list_used_up_by_the_learner_is_still_judged_by_the_checker_s_copy(capsys):
    def pops(env, max_steps, n_eval_episodes, Qtable, seed):
        def reset(env, seed, episode):
            if not seed:
                return env.reset()
            return env.reset(seed=seed.pop(0) if isinstance(seed, list) else seed[episode])
        return evaluation(reset=reset)(env, max_steps, n_eval_episodes, Qtable, seed)

    check_evaluate_agent(pops)
    assert "✓ evaluate_agent is correct" in capsys.readouterr().out


def test_a_config_changed_by_the_learner_s_loop_is_not_the_one_judged(capsys):
    def changes_its_config(env, config, rng):
        table = training()(env, config, rng)
        object.__setattr__(config, "max_steps", 1)  # past the frozen dataclass
        return table

    check_train(changes_its_config, SHORT)
    assert "✓ train is correct" in capsys.readouterr().out


@pytest.mark.parametrize("check, fn, extra, message", CASES)
def test_the_mistake_is_named(check, fn, extra, message):
    with pytest.raises(ExerciseError) as err:
        check(fn, *extra)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("check, fn, extra, message", CASES[::7])
def test_the_mistake_is_named_on_the_hidden_cases_too(check, fn, extra, message):
    with pytest.raises(ExerciseError) as err:
        check(fn, *extra, seed=3)
    assert message in str(err.value)


def catalogue():
    """Every message the catalogue can give (the fixed part of formatted ones)."""
    lists = [mistakes.GREEDY, mistakes.DECAY, mistakes.Q_LEARNING, mistakes.SARSA,
             mistakes.DOUBLE_Q_LEARNING, mistakes.EVALUATION]
    named = [mistakes.INVERTED, mistakes.NEVER_EXPLORES, mistakes.ALWAYS_EXPLORES, mistakes.GLOBAL_RANDOM,
             mistakes.OTHER_GENERATOR, mistakes.ACTION_SPACE_SAMPLE, mistakes.STALE_STATE,
             mistakes.IGNORED_ACTION,
             mistakes.CONSTANT_EPSILON, mistakes.EPSILON_PER_STEP, mistakes.HARD_CODED_SCHEDULE,
             watch.NO_CAP, watch.NO_BREAK, watch.NO_BREAK_TRUNCATED, watch.ONE_RESET, watch.TOO_MANY_RESETS]
    messages = {m for entries in lists for m, _ in entries} | set(named) | set(mistakes.LOOP.values())
    messages |= {hint for _, hint in mistakes.CRASHES}
    return {m.split("{")[0] for m in messages}


def test_every_message_of_the_catalogue_is_tested():
    asserted = [case.values[3] for case in CASES]
    untested = [m for m in catalogue() if not any(m in a or a in m for a in asserted)]
    assert not untested


def as_q_learner(variant):
    def fn(q, s, a, r, s2, done, lr, gamma):
        return variant(q, dict(state=s, action=a, reward=r, new_state=s2, terminated=done,
                               learning_rate=lr, discount_factor=gamma))
    return fn


def as_double_learner(variant):
    def fn(qa, qb, s, a, r, s2, done, lr, gamma):
        return variant(qa, qb, dict(state=s, action=a, reward=r, new_state=s2, terminated=done,
                                    learning_rate=lr, discount_factor=gamma))
    return fn


def as_sarsa_learner(variant):
    def fn(q, s, a, r, s2, a2, done, lr, gamma):
        return variant(q, dict(state=s, action=a, reward=r, new_state=s2, new_action=a2,
                               terminated=done, learning_rate=lr, discount_factor=gamma))
    return fn


@pytest.mark.parametrize("seed", [0, 13, 42])
def test_each_catalogued_mistake_is_told_apart_from_the_others_on_many_case_sets(seed):
    for check, entries, adapt in [(check_q_learning_update, mistakes.Q_LEARNING, as_q_learner),
                                  (check_sarsa_update, mistakes.SARSA, as_sarsa_learner),
                                  (check_double_q_learning_update, mistakes.DOUBLE_Q_LEARNING,
                                   as_double_learner),
                                  (check_decay_epsilon, mistakes.DECAY, lambda f: f)]:
        for message, variant in entries:
            with pytest.raises(ExerciseError) as err:
                check(adapt(variant), seed=seed)
            assert str(err.value) == message
