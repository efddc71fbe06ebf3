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


def test_a_process_left_behind_by_the_learner_s_code_does_not_hold_the_check():
    import os
    import posix  # not os.fork, which a check refuses: this child would outlive the check

    forked = []

    def leaves_a_process(episode, min_epsilon, max_epsilon, decay_rate):
        if not forked:
            forked.append(True)
            if posix.fork() == 0:
                time.sleep(4)  # holding a copy of the pipe to the waiting checker
                os._exit(0)
        return decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)

    start = time.monotonic()
    check_decay_epsilon(leaves_a_process)
    assert time.monotonic() - start < 3


def test_forking_is_refused_in_one_line_so_a_fork_bomb_stops_at_once():
    import os

    def forks(episode, min_epsilon, max_epsilon, decay_rate):
        for _ in range(3):  # 8 copies of the check if forking were let through
            try:
                os.fork()
            except Exception:  # noqa: BLE001, S110 - the refusal is not an Exception to swallow
                pass
        return decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)

    message = refused(check_decay_epsilon, forks, "forks called os.fork()")
    assert message == ("forks called os.fork(): a check cannot start processes, so compute the "
                       "result in this one")
    assert os.fork is not None and os.fork.__module__ == "posix"  # put back after the call


@pytest.mark.parametrize("isolate", [True, False])
def test_input_is_named_at_once(isolate, monkeypatch):
    import builtins

    monkeypatch.setattr(judging, "can_isolate", lambda: isolate)
    typed_in = builtins.input

    def asks(state_space, action_space):
        return np.zeros((int(input("size? ")), action_space))

    message = refused(check_initialize_q_table, asks, "asks waited in input()")
    assert message == ("asks waited in input(): a check cannot wait for typing, so give the value "
                       "as an argument")
    assert builtins.input is typed_in


@pytest.mark.parametrize("isolate", [True, False])
@pytest.mark.parametrize(("leave", "shown"), [(KeyboardInterrupt, "KeyboardInterrupt()"),
                                              (SystemExit(3), "SystemExit(3)")])
def test_a_function_that_raises_an_exit_is_told_in_one_line(isolate, leave, shown, monkeypatch):
    monkeypatch.setattr(judging, "can_isolate", lambda: isolate)

    def initialize_q_table(state_space, action_space):
        raise leave

    message = refused(check_initialize_q_table, initialize_q_table, "raised")
    assert message == (f"calling initialize_q_table raised {shown}: a checked function must "
                       "return its result")


@pytest.mark.parametrize("isolate", [True, False])
def test_a_real_ctrl_c_stops_the_check_at_once_and_the_next_check_runs(isolate, monkeypatch, capsys):
    import os
    import signal

    monkeypatch.setattr(judging, "can_isolate", lambda: isolate)

    def slow(episode, min_epsilon, max_epsilon, decay_rate):
        print("thinking about", episode)
        time.sleep(2)
        return decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)

    ctrl_c = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    ctrl_c.start()
    with pytest.raises(KeyboardInterrupt):
        check_decay_epsilon(slow)
    assert time.monotonic() - start < 1.5
    assert capsys.readouterr().out == "thinking about 0\n"  # printed before the Ctrl-C: kept
    check_decay_epsilon(decay_epsilon)
    assert "decay_epsilon is correct" in capsys.readouterr().out


def test_print_is_kept_when_the_checker_ends_code_stuck_in_c(short_limits, capsys):
    def sums_for_ever(Qtable, state, epsilon, rng):
        print("summing")
        return sum(range(10**11)) % Qtable.shape[1]

    refused(check_epsilon_greedy, sums_for_ever, "did not return within 0.8 s")
    assert capsys.readouterr().out == "summing\n"


def test_print_comes_out_while_the_check_runs_in_order_with_stderr(monkeypatch):
    import io
    import sys

    written = []

    class Recorded(io.StringIO):
        def __init__(self, kind):
            super().__init__()
            self.kind = kind

        def write(self, text):
            written.append((time.monotonic(), self.kind, text))
            return len(text)

    slept = []

    def slow_at_first(episode, min_epsilon, max_epsilon, decay_rate):
        if not slept:
            slept.append(True)
            print("out", 1, end=" ")
            print("then", flush=True)
            print("err", 2, file=sys.stderr)
            print("out", 3)
            time.sleep(0.6)
        return decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)

    monkeypatch.setattr(sys, "stdout", Recorded("out"))
    monkeypatch.setattr(sys, "stderr", Recorded("err"))
    check_decay_epsilon(slow_at_first)
    end = time.monotonic()
    assert [(kind, text) for _, kind, text in written][:3] == [
        ("out", "out 1 then\n"), ("err", "err 2\n"), ("out", "out 3\n")]
    assert end - written[2][0] > 0.5  # shown before the sleep, not when the check ended
    assert written[-1][2].startswith("✓ decay_epsilon is correct")


def test_a_lot_of_printing_costs_about_what_printing_costs(capsys):
    printed = []

    def chatty(state_space, action_space):
        if not printed:  # 32 MB in all
            printed.append(True)
            print("x" * (32 * 2**20))
        return np.zeros((state_space, action_space))

    start = time.monotonic()
    check_initialize_q_table(chatty)
    assert time.monotonic() - start < 3  # collecting it in one growing bytes took 6 s
    out = capsys.readouterr().out
    assert out.startswith("x" * (32 * 2**20) + "\n") and "initialize_q_table is correct" in out


def test_what_would_go_to_the_notebook_is_dropped_and_said_once(capsys):
    from jupyter_client.session import Session  # in a kernel, display() and figures send with it

    def shows(state_space, action_space):
        for _ in range(2):
            Session().send(None, "display_data", {"data": {"text/plain": "a table"}})
        return np.zeros((state_space, action_space))

    check_initialize_q_table(shows)
    out = capsys.readouterr().out
    assert out.startswith(probes.HIDDEN + "\n") and out.count(probes.HIDDEN) == 1
    assert "initialize_q_table is correct" in out
