"""No check hangs: code blocked in C (a sleep, a lock, one huge sum) is stopped, in one line.

Each test uses a short time limit, so it takes about a second.
"""

import re
import threading
import time

import numpy as np
import pytest
from right_answers import decay_epsilon

import qlearn_helpers.grading.judging as judging
from qlearn_helpers.grading import ExerciseError, probes
from qlearn_helpers.grading.checks import (
    check_decay_epsilon,
    check_epsilon_greedy,
    check_evaluate_agent,
    check_initialize_q_table,
)


@pytest.fixture
def short_limits(monkeypatch):
    monkeypatch.setattr(judging, "TIME_LIMIT", 0.3)
    monkeypatch.setattr(probes, "GRACE", 0.5)


def refused(check, fn, match):
    start = time.monotonic()
    with pytest.raises(ExerciseError, match=re.escape(match)) as err:
        check(fn)
    assert "\n" not in str(err.value)
    assert time.monotonic() - start < 5
    return str(err.value)


def test_a_sleep_is_stopped_at_the_time_limit_and_named(short_limits):
    def sleeps(state_space, action_space):
        time.sleep(10**6)
        return np.zeros((state_space, action_space))

    message = refused(check_initialize_q_table, sleeps, "stopped after 0.3 s")
    assert message == ("sleeps was stopped after 0.3 s while it waited in `time.sleep(10**6)`: a check "
                       "cannot wait, so remove the wait")


def test_a_lock_that_is_never_released_is_stopped(short_limits):
    lock = threading.Lock()

    def waits_for_itself(episode, min_epsilon, max_epsilon, decay_rate):
        with lock:
            lock.acquire()
        return max_epsilon

    refused(check_decay_epsilon, waits_for_itself, "stopped after 0.3 s while it waited in `lock.acquire()`")


def test_one_huge_sum_in_c_is_ended_with_its_process(short_limits):
    def sums_for_ever(Qtable, state, epsilon, rng):
        return sum(range(10**11)) % Qtable.shape[1]

    message = refused(check_epsilon_greedy, sums_for_ever, "did not return within 0.8 s")
    assert message.startswith("sums_for_ever did not return within 0.8 s and could not be stopped, so "
                              "the checker ended it: it is stuck inside one long call")


def test_a_blocked_loop_stops_too(short_limits):
    def sleeps_between_steps(env, max_steps, n_eval_episodes, Qtable, seed):
        env.reset()
        time.sleep(60)

    refused(check_evaluate_agent, sleeps_between_steps, "stopped after 0.3 s")


def test_a_check_that_ends_its_process_says_so():
    import os

    def leaves(episode, min_epsilon, max_epsilon, decay_rate):
        os._exit(3)

    refused(check_decay_epsilon, leaves, "leaves ended the checker's process")


def test_nothing_the_learner_s_code_changes_outlives_the_check(capsys):
    changed = []

    def right_but_noisy(episode, min_epsilon, max_epsilon, decay_rate):
        changed.append(episode)
        print("computing", episode)
        return decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)

    check_decay_epsilon(right_but_noisy)
    out = capsys.readouterr().out
    assert "computing 0" in out and out.rstrip().endswith("decay_epsilon is correct: 20 cases, "
                                                          "episode 0 included")
    assert changed == []  # the check ran in a child process: only its output came back


def test_without_a_child_process_the_alarm_still_stops_a_sleep(short_limits, monkeypatch):
    monkeypatch.setattr(judging, "can_isolate", lambda: False)  # as on a system without fork

    def sleeps(episode, min_epsilon, max_epsilon, decay_rate):
        time.sleep(10**6)

    refused(check_decay_epsilon, sleeps,
            "sleeps was stopped after 0.3 s while it waited in `time.sleep(10**6)`")
