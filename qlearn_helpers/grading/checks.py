"""Exercise checkers: run the learner's function, compare with the package's, name the mistake.

Each check_* prints one "correct" line, or raises ExerciseError, which Jupyter shows as one
short message instead of a traceback. Every check runs on fully seeded cases; `seed=` picks
another set of them (the graders' hidden tests use one).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from . import mistakes
from .judging import (
    Crash,
    ExerciseError,
    call,
    checker,
    close,
    name_mistake,
    not_a_number,
    outcome,
    passed,
    real,
    refuse_the_package,
    show,
    tabular,
)
from .loops import check_evaluate_agent, check_train
from .probes import (
    Decision,
    GlobalRandomness,
    ProbeRng,
    explore_probabilities,
    explored,
    without_ties,
)

__all__ = ["ExerciseError", "check_initialize_q_table", "check_epsilon_greedy",
           "check_decay_epsilon", "check_q_learning_update", "check_sarsa_update",
           "check_double_q_learning_update", "check_evaluate_agent", "check_train"]


@checker
def check_initialize_q_table(fn: Callable, *, seed: int = 0) -> None:
    """initialize_q_table(state_space, action_space): a new, writable float64 table of zeros."""
    refuse_the_package(fn, "initialize_q_table")
    rng = np.random.default_rng([seed, 2])
    sizes = [(48, 4), (16, 4), (500, 6)]  # always; the seed adds random ones
    while len(sizes) < 6:
        n_states, n_actions = int(rng.integers(2, 600)), int(rng.integers(2, 10))
        if n_states != n_actions:
            sizes.append((n_states, n_actions))
    for n_states, n_actions in sizes:
        table = call(fn, n_states, n_actions)
        if not isinstance(table, np.ndarray):
            raise ExerciseError(f"return a numpy array (np.zeros), not {type(table).__name__}")
        if type(table) is not np.ndarray:
            raise ExerciseError(f"return a plain numpy array, np.zeros((state_space, action_space)), "
                                f"not a {type(table).__name__}: it indexes and computes differently")
        if table.shape == (n_actions, n_states):
            raise ExerciseError("the shape is transposed: one row per state, one column per action")
        if table.shape == (n_states * n_actions,):
            raise ExerciseError("that is one long row: a Q-table has one row per state and one "
                                "column per action, np.zeros((state_space, action_space))")
        if table.shape == (48, 4) != (n_states, n_actions):
            raise ExerciseError(f"for {n_states} states and {n_actions} actions you returned a "
                                "(48, 4) table: use state_space and action_space, not fixed numbers")
        if table.shape != (n_states, n_actions):
            raise ExerciseError(f"for {n_states} states and {n_actions} actions the shape must be "
                                f"({n_states}, {n_actions}), got {table.shape}")
        if not np.array_equal(table, tabular.initialize_q_table(n_states, n_actions)):
            raise ExerciseError("every entry must start at 0: the agent knows nothing yet "
                                "(np.zeros, not np.ones or np.empty)")
        if not np.issubdtype(table.dtype, np.floating):
            raise ExerciseError(f"use floats (np.zeros does), not {table.dtype}: Q-values will be "
                                "fractions")
        if table.dtype != np.float64 and np.finfo(table.dtype).precision > 15:
            raise ExerciseError(f"use float64 (np.zeros' default), not {table.dtype}: the course, "
                                "numpy and Gymnasium compute in float64, and a longer float is "
                                "slower and not the same on every machine")
        if table.dtype != np.float64:
            raise ExerciseError(f"use float64 (np.zeros' default), not {table.dtype}: it rounds "
                                f"Q-values to about {np.finfo(table.dtype).precision} digits, so "
                                "small updates are lost")
        if not table.flags.writeable:
            raise ExerciseError("the table is read-only (np.broadcast_to gives such a view), so no "
                                "update could change it: return np.zeros((state_space, action_space))")
        again = call(fn, n_states, n_actions)
        if isinstance(again, np.ndarray) and np.shares_memory(table, again):
            raise ExerciseError("two calls returned the same table: each call must create a new "
                                "one (np.zeros inside the function), or every training run would "
                                "start from the last one's values")
    passed("initialize_q_table", f"{len(sizes)} sizes, each a new float64 table")


def _greedy_cases(seed, n=60):
    """(Qtable, state, epsilon, rng seed): tables of 3 to 6 actions, epsilons from 0 to 1."""
    rng = np.random.default_rng([seed, 3])
    fixed = [0.0, 1.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 0.0, 0.6]
    for i in range(n):
        n_actions = (4, 6, 3)[i % 3]
        epsilon = fixed[i % len(fixed)] if i < 40 else round(float(rng.random()), 3)
        yield rng.normal(size=(8, n_actions)), int(rng.integers(8)), epsilon, [seed, 3, i]


RUNAWAY = ("your code drew {n:,} random numbers for one action: does a loop in epsilon_greedy never "
           "end? Flip one coin, rng.random() < epsilon, and draw at most one random action")


@checker
def check_epsilon_greedy(fn: Callable, *, seed: int = 0) -> None:
    """epsilon_greedy(Qtable, state, epsilon, rng): greedy, or random with probability epsilon."""
    refuse_the_package(fn, "epsilon_greedy")
    cases, results, ds, used_global = list(_greedy_cases(seed)), [], [], False
    for q, state, epsilon, rng_seed in cases:
        rng, table = ProbeRng(rng_seed, runaway=RUNAWAY), q.copy()
        with GlobalRandomness() as randomness:
            action = call(fn, table, state, epsilon, rng, crashes=True)
        used_global |= randomness.used
        if not np.array_equal(table, q):
            raise ExerciseError("epsilon_greedy changed the Q-table: it only reads it")
        if isinstance(action, np.ndarray) and action.ndim == 0:
            raise ExerciseError(f"return one action as a whole number, not a 0-d array "
                                f"({action!r}, as np.where gives): int(...) of it, or an if/else")
        results.append(action)
        ds.append(Decision.from_log(rng.log, action))
    if used_global:
        raise ExerciseError(mistakes.GLOBAL_RANDOM)
    greedy = [{int(np.argmax(q[s]))} for q, s, _, _ in cases]
    labels = [explored(d, g, c[0].shape[1]) if isinstance(d.action, (int, np.integer)) else None
              for d, g, c in zip(ds, greedy, cases)]
    bad = [i for i, (d, g, label) in enumerate(zip(ds, greedy, labels))
           if label is None and not (isinstance(d.action, (int, np.integer)) and d.action in g)]
    if bad:
        got = [results[i] for i in bad]
        want = [cases[i][0][cases[i][1]].argmax() for i in bad]
        variants = [(m, [outcome(f, cases[i][0], cases[i][1]) for i in bad]) for m, f in mistakes.GREEDY]
        message = name_mistake(got, want, variants, share=1.0)
        if message:
            raise ExerciseError(message)
        q, state, epsilon, _ = cases[bad[0]]
        if isinstance(ds[bad[0]].action, Crash):
            raise ExerciseError(ds[bad[0]].action.message)
        if not isinstance(ds[bad[0]].action, (int, np.integer)):
            raise ExerciseError(f"return one action, a whole number such as np.argmax(Qtable[state]) "
                                f"gives; got {ds[bad[0]].action!r}")
        if (ds[bad[0]].coins and not ds[bad[0]].draws) or not any(d.coins or d.draws for d in ds):
            raise ExerciseError(mistakes.OTHER_GENERATOR)
        raise ExerciseError(f"with epsilon={epsilon} your code returned {ds[bad[0]].action}, which is "
                            f"neither the greedy action {int(q[state].argmax())} nor a number drawn "
                            "from rng: draw the random action with rng.integers(n_actions), so the "
                            "checker (and a seed) can follow it")
    for d, label, (q, _, _, _), g in zip(ds, labels, cases, greedy):
        if label:
            d = without_ties(d, g, q.shape[1])
            options = next(o for o, v, _ in reversed(d.draws) if v == d.action)
            message = mistakes.exploring_draw(options, q.shape[1], q.shape[0], g, d.action)
            if message:
                raise ExerciseError(message)
    probabilities, inconsistent = explore_probabilities(ds, labels)
    if inconsistent:
        raise ExerciseError("the checker could not tell when your code explores: flip one coin, "
                            "rng.random() < epsilon, and draw the random action only then")
    message = mistakes.exploring_rate([c[2] for c in cases], probabilities)
    if message:
        raise ExerciseError(message)
    passed("epsilon_greedy", f"greedy at epsilon 0, a random action with probability epsilon on "
           f"{len(cases)} tables, every draw from rng")


def _decay_cases(seed, n=20):
    """(episode, min_epsilon, max_epsilon, decay_rate): episode 0, the article's, and random ones."""
    rng = np.random.default_rng([seed, 5])
    cases = [(0, 0.05, 1.0, 0.0005), (1000, 0.05, 1.0, 0.0005), (5000, 0.05, 1.0, 0.0005),
             (30, 0.1, 0.8, 0.05)]
    while len(cases) < n:
        rate = float(10 ** rng.uniform(-4, -1.3))
        cases.append((max(1, int(rng.uniform(0.2, 4) / rate)), round(float(rng.uniform(0.01, 0.3)), 3),
                      round(float(rng.uniform(0.5, 1.0)), 3), rate))
    return cases


@checker
def check_decay_epsilon(fn: Callable, *, seed: int = 0) -> None:
    """decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate) against the package's."""
    refuse_the_package(fn, "decay_epsilon")
    cases = _decay_cases(seed)
    returned = [call(fn, *c) for c in cases]
    bad = next((r for r in returned if real(r) is None), False)
    if bad is not False:
        raise ExerciseError(not_a_number(bad, "epsilon for this episode"))
    got = [real(r) for r in returned]
    want = [tabular.decay_epsilon(*c) for c in cases]
    if all(close(g, w) for g, w in zip(got, want)):
        return passed("decay_epsilon", f"{len(cases)} cases, episode 0 included")
    variants = [(m, [f(*c) for c in cases]) for m, f in mistakes.DECAY]
    message = name_mistake(got, want, variants)
    if message:
        raise ExerciseError(message)
    i = next(i for i, (g, w) in enumerate(zip(got, want)) if not close(g, w))
    episode, lo, hi, rate = cases[i]
    w, g = show(want[i], returned[i])
    if episode == 0:
        raise ExerciseError(f"at episode 0 epsilon must be max_epsilon={hi}, got {g}")
    raise ExerciseError(f"decay_epsilon{cases[i]} should be {w}, got {g}: "
                        "min_epsilon + (max_epsilon - min_epsilon) * exp(-decay_rate * episode)")


def transitions(seed: int, n: int = 24, n_states: int = 8, n_actions: int = 4, tables: int = 1,
                n_best: int = 6) -> list[tuple[list[np.ndarray], dict[str, Any]]]:
    """Seeded cases (Q-tables, transition, settings): every third terminal, every eighth a self-loop.

    In the first n cases a, a' and the best next actions differ, so a mistake that mixes them up
    changes the result; with two tables, Qtable_b's value of Qtable_a's best next action is above
    Qtable_a's own on every other case. The n_best cases after them update the best next
    action itself, half of them on a self-loop (s' = s): there the future must be read before
    the cell changes, and it is that cell's value.
    """
    rng = np.random.default_rng([seed, 4])
    cases = []
    for i in range(n + n_best):
        best_next = i >= n
        loop = i % 2 == 0 if best_next else i % 8 == 7
        while True:
            qs = [rng.normal(scale=2.0, size=(n_states, n_actions)) for _ in range(tables)]
            state = int(rng.integers(n_states))
            new_state = state if loop else int(rng.choice([s for s in range(n_states) if s != state]))
            best = {int(np.argmax(q[new_state])) for q in [*qs, sum(qs)]}
            b_above = tables == 1 or (qs[1][new_state, np.argmax(qs[0][new_state])]
                                      > qs[0][new_state].max()) == (i % 2 == 0)
            if len(best) == min(len(qs) + (len(qs) > 1), n_actions - 1) and b_above:
                break
        others = [a for a in range(n_actions) if a not in best]
        if best_next:
            action = int(np.argmax(qs[0][new_state]))
            new_action = action if loop else int(rng.choice(others))
        else:
            action = int(rng.choice(others))
            new_action = int(rng.choice([a for a in others if a != action] or others))
        cases.append((qs, {"state": state, "action": action, "reward": float(rng.normal(-1, 1)),
                           "new_state": new_state, "new_action": new_action,
                           "terminated": i % 3 == 0 and not best_next,
                           "learning_rate": (0.1, 0.3, 0.5, 0.7, 0.9, 1.0)[i % 6],
                           "discount_factor": (0.9, 0.5, 0.95, 0.8, 1.0)[i % 5]}))
    return cases


def _run(update, qs, case):
    """(tables after, returned value) of update(*tables, case) on copies of the tables."""
    tables = [q.copy() for q in qs]
    value = update(*tables, case)
    return (*tables, value if value is None or isinstance(value, str) else value)


def _same_update(a, b):
    if not (isinstance(a, tuple) and isinstance(b, tuple)):
        return False, False
    return all(close(x, y) for x, y in zip(a[:-1], b[:-1])), close(a[-1], b[-1])


def _check_update(fn, name, reference, args, variants, seed, tables=1, n_actions=4):
    """Compare the learner's update rule with the package's on seeded transitions; name the mistake."""
    cases = transitions(seed, n_actions=n_actions, tables=tables)

    def learner(*qs_and_case):
        *qs, c = qs_and_case
        value = call(fn, *qs, *args(c))
        if value is not None and real(value) is None:
            raise ExerciseError(not_a_number(value, "the TD error"))
        return value

    got = [_run(learner, qs, c) for qs, c in cases]
    want = [_run(lambda *x: reference(*x[:-1], *args(x[-1])), qs, c) for qs, c in cases]
    if all(all(_same_update(g, w)) for g, w in zip(got, want)):
        n_loops = sum(c["state"] == c["new_state"] for _, c in cases)
        n_end = sum(c["terminated"] for _, c in cases)
        n_best = sum(c["action"] == np.argmax(qs[0][c["new_state"]]) for qs, c in cases)
        return passed(name, f"it matches the package on {len(cases)} transitions ({n_end} terminal, "
                            f"{n_loops} where the agent stays in its state, {n_best} that update "
                            "the best next action)")
    results = [(m, [outcome(_run, f, qs, c) for qs, c in cases]) for m, f in variants]
    message = name_mistake(got, want, results, _same_update)
    if message:
        raise ExerciseError(message)
    i = next(i for i, (g, w) in enumerate(zip(got, want)) if not all(_same_update(g, w)))
    (qs, c), g, w = cases[i], got[i], want[i]
    changed, *others = [sorted((int(s), int(a)) for s, a in np.argwhere(~np.isclose(after, q)))
                        for q, after in zip(qs, g[:-1])]
    table = "Qtable" if tables == 1 else "Qtable_a"
    if others and others[0]:
        raise ExerciseError(f"your code changed Qtable_b (cells {others[0]}): only "
                            "Qtable_a[state, action] may change; Qtable_b only values the next "
                            "action (the caller swaps the tables on half of the steps)")
    if not changed:
        raise ExerciseError(f"{table} did not change: write the new value into "
                            f"{table}[state, action], in place")
    if changed != [(c["state"], c["action"])]:
        raise ExerciseError(f"only {table}[state, action] may change; your code changed "
                            f"cells {changed} (state={c['state']}, action={c['action']})")
    setting = (f"state={c['state']}, action={c['action']}, reward={c['reward']:.3f}, new_state="
               f"{c['new_state']}, terminated={c['terminated']}, learning_rate={c['learning_rate']}, "
               f"discount_factor={c['discount_factor']}")
    s, a = c["state"], c["action"]
    if not close(g[0][s, a], w[0][s, a]):
        want_cell, got_cell = show(w[0][s, a], g[0][s, a])
        kind = getattr(g[-1], "dtype", np.float64)
        hint = (f" (your TD error is a {kind}: compute in float64 for full precision)"
                if kind != np.float64 else "")
        raise ExerciseError(f"with {setting}: {table}[state, action] should become "
                            f"{want_cell}, got {got_cell}{hint}")
    want_td, got_td = show(w[-1], g[-1])
    raise ExerciseError(f"with {setting}: return the TD error, target - old {table}[state, action] "
                        f"(here {want_td}); got {got_td}")


@checker
def check_q_learning_update(fn: Callable, *, seed: int = 0) -> None:
    """q_learning_update(Qtable, state, action, reward, new_state, terminated, lr, gamma)."""
    refuse_the_package(fn, "q_learning_update")
    _check_update(fn, "q_learning_update", tabular.q_learning_update,
                  lambda c: (c["state"], c["action"], c["reward"], c["new_state"], c["terminated"],
                             c["learning_rate"], c["discount_factor"]), mistakes.Q_LEARNING, seed)


@checker
def check_sarsa_update(fn: Callable, *, seed: int = 0) -> None:
    """sarsa_update(Qtable, state, action, reward, new_state, new_action, terminated, lr, gamma)."""
    refuse_the_package(fn, "sarsa_update")
    _check_update(fn, "sarsa_update", tabular.sarsa_update,
                  lambda c: (c["state"], c["action"], c["reward"], c["new_state"], c["new_action"],
                             c["terminated"], c["learning_rate"], c["discount_factor"]),
                  mistakes.SARSA, seed)


@checker
def check_double_q_learning_update(fn: Callable, *, seed: int = 0) -> None:
    """double_q_learning_update(Qtable_a, Qtable_b, state, action, reward, new_state, terminated,
    lr, gamma): only Qtable_a[state, action] moves, towards B's value of A's best next action."""
    refuse_the_package(fn, "double_q_learning_update")
    _check_update(fn, "double_q_learning_update", tabular.double_q_learning_update,
                  lambda c: (c["state"], c["action"], c["reward"], c["new_state"], c["terminated"],
                             c["learning_rate"], c["discount_factor"]),
                  mistakes.DOUBLE_Q_LEARNING, seed, tables=2, n_actions=5)
