"""The checkers accept right answers, reject fakes, and name the common mistakes."""

import numpy as np
import pytest

from qlearn_helpers import (
    Config,
    decay_epsilon,
    epsilon_greedy,
    evaluate_agent,
    initialize_q_table,
    q_learning_update,
    train,
)
from qlearn_helpers.checks import (
    ExerciseError,
    check_decay_epsilon,
    check_epsilon_greedy,
    check_evaluate_agent,
    check_initialize_q_table,
    check_q_learning_update,
    check_train,
)


def not_written(*args):
    raise NotImplementedError


def fails(check, fn, *extra, match):
    with pytest.raises(ExerciseError, match=match):
        check(fn, *extra)


def test_right_answers_pass(capsys):
    check_initialize_q_table(initialize_q_table)
    check_epsilon_greedy(epsilon_greedy)
    check_decay_epsilon(decay_epsilon)
    check_q_learning_update(q_learning_update)
    check_evaluate_agent(evaluate_agent)
    check_train(lambda env, config, rng: train(env, config, progress=False).Qtable,
                Config(n_training_episodes=300))
    assert capsys.readouterr().out.count("✓") == 6


@pytest.mark.parametrize("check", [check_initialize_q_table, check_epsilon_greedy,
                                   check_decay_epsilon, check_q_learning_update,
                                   check_evaluate_agent])
def test_untouched_exercise_says_what_to_do(check):
    fails(check, not_written, match="not written yet")


def test_untouched_training_loop_says_what_to_do():
    fails(check_train, not_written, Config(n_training_episodes=10), match="not written yet")


def test_constant_and_hard_coded_fakes_are_rejected():
    fails(check_initialize_q_table, lambda s, a: np.zeros((48, 4)), match="shape must be")
    fails(check_epsilon_greedy, lambda q, s, e, rng: 0, match="epsilon")
    fails(check_decay_epsilon, lambda *a: 1.0, match="decay_epsilon")
    fails(check_decay_epsilon, lambda *a: 0.05, match="max_epsilon")
    fails(check_q_learning_update, lambda *a: 0.0, match="did not change")
    fails(check_evaluate_agent, lambda *a: (-13.0, 0.0), match="max_steps|expected")
    safe = np.zeros((48, 4))
    safe[36, 0], safe[24:35, 1], safe[35, 2] = 1, 1, 1
    fails(check_train, lambda env, config, rng: safe, Config(n_training_episodes=10),
          match="reset the env once per episode")


def test_q_table_mistakes_are_named():
    fails(check_initialize_q_table, lambda s, a: np.zeros((a, s)), match="transposed")
    fails(check_initialize_q_table, lambda s, a: np.ones((s, a)), match="start at 0")
    fails(check_initialize_q_table, lambda s, a: [[0] * a] * s, match="numpy array")
    fails(check_initialize_q_table, lambda s, a: np.zeros((s, a), dtype=int), match="floats")


def test_epsilon_greedy_mistakes_are_named():
    def flat_argmax(q, s, e, rng):
        return int(rng.integers(q.shape[1])) if rng.random() < e else int(np.argmax(q))

    def inverted(q, s, e, rng):
        return int(rng.integers(q.shape[1])) if rng.random() > e else int(np.argmax(q[s]))

    def global_random(q, s, e, rng):
        return int(np.random.randint(q.shape[1])) if np.random.random() < e else int(np.argmax(q[s]))

    def never_explores_to_greedy(q, s, e, rng):
        best = int(np.argmax(q[s]))
        if rng.random() < e:
            return int(rng.choice([a for a in range(q.shape[1]) if a != best]))
        return best

    fails(check_epsilon_greedy, flat_argmax, match="wrong axis")
    fails(check_epsilon_greedy, inverted, match="always be the greedy|rng.random\\(\\) < epsilon")
    fails(check_epsilon_greedy, global_random, match="rng argument")
    fails(check_epsilon_greedy, never_explores_to_greedy, match="5/8|1/4")


def test_decay_mistakes_are_named():
    fails(check_decay_epsilon, lambda e, lo, hi, r: lo + (hi - lo) * np.exp(r * e), match="grows")
    fails(check_decay_epsilon, lambda e, lo, hi, r: hi + (lo - hi) * np.exp(-r * e), match="episode 0")
    fails(check_decay_epsilon, lambda e, lo, hi, r: lo + (hi - lo) * max(0, 1 - r * e), match="linear")


def update_with(target_fn, in_place=True, returns="td"):
    def update(q, s, a, r, s2, done, lr, gamma):
        target = target_fn(q, r, s2, done, gamma)
        td = target - q[s, a]
        new = q[s, a] + lr * td
        if in_place:
            q[s, a] = new
        return td if returns == "td" else new
    return update


def test_update_mistakes_are_named():
    fails(check_q_learning_update, update_with(lambda q, r, s2, d, g: r if d else r + q[s2].max()),
          match="forgot the discount")
    fails(check_q_learning_update, update_with(lambda q, r, s2, d, g: r if d else r + g * q[s2].min()),
          match="min instead of max")
    fails(check_q_learning_update, update_with(lambda q, r, s2, d, g: r + g * q[s2].max()),
          match="terminal")
    fails(check_q_learning_update,
          update_with(lambda q, r, s2, d, g: r if d else r + g * q[s2].max(), in_place=False,
                      returns="new"), match="returned the new value")

    def returns_new(q, s, a, r, s2, done, lr, gamma):
        td = (r if done else r + gamma * q[s2].max()) - q[s, a]
        q[s, a] += lr * td
        return q[s, a]

    fails(check_q_learning_update, returns_new, match="return the TD error")


def test_training_loop_mistakes_are_named():
    def no_break(env, config, rng):
        q = np.zeros((48, 4))
        for episode in range(config.n_training_episodes):
            state, _ = env.reset()
            for _ in range(config.max_steps):
                action = epsilon_greedy(q, state, 0.3, rng)
                new_state, reward, terminated, truncated, _ = env.step(action)
                q_learning_update(q, state, action, reward, new_state, terminated, 0.7, 0.95)
                state = new_state
        return q

    fails(check_train, no_break, Config(n_training_episodes=60), match="kept stepping")


def test_evaluation_mistakes_are_named():
    def ddof_one(env, max_steps, n, q, seed):
        rewards = []
        for i in range(n):
            state, _ = env.reset(seed=seed[i]) if seed else env.reset()
            total = 0
            for _ in range(max_steps):
                state, r, term, trunc, _ = env.step(int(np.argmax(q[state])))
                total += r
                if term or trunc:
                    break
            rewards.append(total)
        return float(np.mean(rewards)), float(np.std(rewards, ddof=1))

    fails(check_evaluate_agent, ddof_one, match="np.std")


def test_sarsa_checker_passes_the_package_and_names_q_learning_and_terminal_mistakes(capsys):
    from qlearn_helpers import sarsa_update
    from qlearn_helpers.checks import check_sarsa_update

    check_sarsa_update(sarsa_update)
    assert "✓ sarsa_update is correct" in capsys.readouterr().out
    fails(check_sarsa_update, not_written, match="not written yet")
    fails(check_sarsa_update, lambda *a: 0.0, match="did not change")

    def like_q_learning(q, s, a, r, s2, a2, done, lr, gamma):
        td = (r if done else r + gamma * q[s2].max()) - q[s, a]
        q[s, a] += lr * td
        return td

    def bootstraps(q, s, a, r, s2, a2, done, lr, gamma):
        td = r + gamma * q[s2, a2] - q[s, a]
        q[s, a] += lr * td
        return td

    fails(check_sarsa_update, like_q_learning, match="Q-learning's target")
    fails(check_sarsa_update, bootstraps, match="terminal")


def test_a_crash_in_the_learners_code_is_one_readable_line():
    def crashes(q, s, a, r, s2, done, lr, gamma):
        return q[s2, 99]

    with pytest.raises(ExerciseError) as err:
        check_q_learning_update(crashes)
    assert str(err.value).startswith("calling crashes raised IndexError")
    assert "\n" not in str(err.value)
