"""What the checkers hand the learner's code so they can watch it: an rng, an env and a time limit.

- `ProbeRng` is a real numpy Generator (same numbers as `default_rng`) that writes every
  draw into a log. Its `random()` returns a number that also logs what it is compared with,
  so `rng.random() < epsilon` tells the checker the epsilon used, however the code is written.
- `WatchedEnv` logs every reset and step into the same log, and stops a loop that steps past
  `max_steps`, past the end of an episode, or resets too often.
- `run_limited` stops code that runs longer than a few seconds without touching either, and
  `isolated` runs a whole check in a forked child, ended if the learner's code is stuck in C;
  what the child prints is printed here line by line, as it comes.

Stopping happens by raising `Stop`, a BaseException: a learner's `except Exception` cannot
swallow it. A bare `except:` can; so once stopped, `halt` also traces the learner's frames and
raises `Stop` again at their next line, which leaves any handler (normal runs are not traced).
"""

from __future__ import annotations

import builtins
import contextlib
import ctypes
import gc
import io
import linecache
import math
import os
import pickle
import random
import select
import signal
import struct
import sys
import threading
import time
import warnings
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn, SupportsFloat, TypeVar

import gymnasium as gym
import numpy as np
import numpy.typing as npt

_T = TypeVar("_T")
_Size = int | tuple[int, ...] | None
"""The shape of a draw, as numpy takes it: None for one number."""
_Log = list[tuple[Any, ...]]
"""What the checkers watched, in order: ("coin", ...), ("draw", ...), ("reset", ...), ("step", ...)."""


class Stop(BaseException):
    """Stops the learner's code; its message says why."""


class _TimedOut(BaseException):
    pass


_GRADING = os.path.dirname(os.path.abspath(__file__)) + os.sep
"""Code in this folder is the checker's own: a Stop lets it run on, to report."""


def _checkers(frame):
    return frame.f_code.co_filename.startswith(_GRADING)


def _raise_stop(message):
    def tracer(frame, event, arg):
        if _checkers(frame):
            return None  # the checker's own frames run on, to report the Stop
        if event == "line":
            raise Stop(message)
        return tracer
    return tracer


def halt(message: str) -> NoReturn:
    """Raise Stop(message), and again at the next line the learner's code runs if it catches it.

    A trace function raising an error is switched off by Python, so every further env.step
    or rng draw of the learner's halts again; run_limited restores the previous trace.
    """
    tracer = _raise_stop(message)
    frame, learner = sys._getframe(1), False
    while frame is not None:  # the learner's frames: between the checker's here and its caller's
        if not _checkers(frame):
            frame.f_trace, learner = tracer, True
        elif learner:
            break
        frame = frame.f_back
    sys.settrace(tracer)
    raise Stop(message)


class Escaped(Exception):
    """The learner's code raised KeyboardInterrupt or SystemExit itself (not a Ctrl-C); args[0] is it."""


def _refused(who: str, called: str, why: str) -> Callable[..., NoReturn]:
    def refuse(*args, **kwargs):
        halt(f"{who} {called}: {why}")
    return refuse


def _refuse(who: str) -> tuple[Callable[..., Any], Callable[..., Any]]:
    """Put in os.fork and input what halts a call in one line saying why; returns the two replaced.

    A forked copy of a check would run the rest of the check too (a fork bomb in the end), and
    no one can type into a check: it would only wait for the time limit.
    """
    saved = os.fork, builtins.input
    os.fork = _refused(who, "called os.fork()", "a check cannot start processes, so compute "
                       "the result in this one")
    builtins.input = _refused(who, "waited in input()", "a check cannot wait for typing, so "
                              "give the value as an argument")
    return saved


def run_limited(fn: Callable[[], _T], seconds: float, message: str | Callable[[str], str],
                who: str = "the checked code") -> _T:
    """fn() in this thread, stopped with Stop(message) if it runs longer than seconds.

    message may be a function, asked when the time is up (it may look at what fn did); it gets
    the line of code the time limit found running ("" when it cannot tell). In the
    main thread an alarm signal stops it, which also ends a wait such as time.sleep or a lock's
    acquire; elsewhere an exception is sent to the thread, which lands between two bytecodes.
    Code stuck in one long C call (sum(range(10**11))) is out of reach of both: `isolated`
    ends the whole process then. fn calling os.fork or input is stopped at once (Stop naming
    who); fn raising KeyboardInterrupt or SystemExit itself raises Escaped, while a real
    Ctrl-C goes through as it came.
    """
    _tell(("call", seconds))  # before the alarm is set, so it cannot interrupt this
    previous_trace = sys.gettrace()
    refused = _refuse(who)
    state = {"running": True, "fired": False, "interrupted": False}
    use_signal = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if use_signal:
        def ring(signum, frame):
            if state["running"]:
                state["fired"] = True
                if frame is not None and "line" not in state:
                    state["line"] = linecache.getline(frame.f_code.co_filename, frame.f_lineno).strip()
                raise _TimedOut
        previous_handler = signal.signal(signal.SIGALRM, ring)
        previous_interrupt = signal.getsignal(signal.SIGINT)
        if callable(previous_interrupt):  # tells a Ctrl-C from a KeyboardInterrupt fn raised
            def interrupted(signum, frame):
                state["interrupted"] = True
                previous_interrupt(signum, frame)
            signal.signal(signal.SIGINT, interrupted)
        # again every second, in case the learner's code caught it (except BaseException)
        signal.setitimer(signal.ITIMER_REAL, seconds, 1.0)
    else:
        thread, lock = threading.get_ident(), threading.Lock()

        def arm(delay):
            state["timer"] = threading.Timer(delay, fire)
            state["timer"].daemon = True
            state["timer"].start()

        def fire():
            with lock:
                if state["running"]:
                    state["fired"] = True
                    # Raised in the learner's thread at its next Python instruction.
                    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread),
                                                               ctypes.py_object(_TimedOut))
                    arm(1.0)

        arm(seconds)
    try:
        try:
            return fn()
        finally:
            state["running"] = False  # first: a signal arriving from here on is ignored
            if sys.gettrace() is not previous_trace:  # halt() traced the learner's code
                sys.settrace(previous_trace)  # before what follows, which must not be traced
            os.fork, builtins.input = refused
            if use_signal:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, previous_handler)
                if callable(previous_interrupt):
                    signal.signal(signal.SIGINT, previous_interrupt)
            else:
                with lock:
                    state["timer"].cancel()
                if state["fired"]:  # fired while fn was returning: drop it if still pending
                    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread), None)
            _tell(("back",))
    except _TimedOut:
        raise Stop(message(state.get("line", "")) if callable(message) else message) from None
    except (KeyboardInterrupt, SystemExit) as error:
        if state["interrupted"]:
            raise
        raise Escaped(error) from None


# --- running a whole check in a child process -------------------------------------------------

GRACE = 2.0
"""Seconds past a call's time limit before the process running it is ended (the alarm rings
again after 1 s, for code that caught the first)."""

_to_parent: list[int] = []
"""The pipe to the checker waiting in the parent, in a child that `isolated` started."""


def _send(fd: int, message: object) -> None:
    data = pickle.dumps(message)
    data = memoryview(struct.pack("!I", len(data)) + data)
    if len(data) <= select.PIPE_BUF:  # written whole or not at all (the usual line of output)
        os.write(fd, data)
        return
    # The time limit's alarm (or a Ctrl-C) raising between two writes would leave half a message.
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM, signal.SIGINT})
    try:
        while data:  # a long message may take more than one write
            data = data[os.write(fd, data):]
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)


def _tell(message: tuple) -> None:
    """Tell the waiting parent (if any): a call of the learner's code begins or ends, or output."""
    if _to_parent:
        _send(_to_parent[0], message)


class _Forwarded(io.TextIOBase):
    """sys.stdout or sys.stderr in the child: each line goes to the parent, which prints it.

    Lines, not every write, are sent (print writes each argument apart); what is left of a line
    goes before any other message, so the parent prints everything in the order it was written.
    """

    encoding = "utf-8"

    def __init__(self, kind: str):
        super().__init__()
        self.kind, self.pending = kind, []

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        if not isinstance(text, str):
            raise TypeError(f"write() argument must be str, not {type(text).__name__}")
        self.pending.append(str(text))
        if "\n" in text:
            self.flush()
        return len(text)

    def flush(self) -> None:
        if self.pending:
            text, self.pending = "".join(self.pending), []
            _tell((self.kind, text))


HIDDEN = "(output other than print inside a check is not shown)"


def _quiet_the_notebook() -> None:
    """In the child: what would go to the notebook (display, a figure, a widget) is dropped, said once.

    Only the kernel's process can send to the notebook; from a fork each message would only
    write a warning into the kernel's log.
    """
    session = sys.modules.get("jupyter_client.session")
    if session is None:
        return
    told = []

    def dropped(*args, **kwargs):
        if not told:
            told.append(True)
            print(HIDDEN)
    session.Session.send = dropped


def _messages(fd: int):
    """The messages of a child, as they come; None when the child is silent for a while."""
    buffer = bytearray()  # not bytes: adding a chunk to bytes copies all that came before
    while True:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if not ready:
            yield None
            continue
        chunk = os.read(fd, 1 << 16)
        if not chunk:
            return
        buffer += chunk
        while len(buffer) >= 4:
            size = struct.unpack_from("!I", buffer)[0]
            if len(buffer) < 4 + size:
                break
            message = pickle.loads(buffer[4:4 + size])
            del buffer[:4 + size]  # cheap: a bytearray drops its front without moving the rest
            yield message


class Unreturned(Exception):
    """The learner's code did not return and could not be stopped: its process was ended."""


def can_isolate() -> bool:
    """True where a check can run in a forked child: Linux, and not already inside one."""
    return sys.platform.startswith("linux") and not _to_parent


def isolated(work: Callable[[], _T], name: str) -> _T:
    """work() run in a forked child: its result or exception; its printed output printed here as it comes.

    The child reports each call of the learner's code (run_limited), its end, and each line
    printed; a call that has not ended GRACE s after its time limit is stuck where no signal
    reaches, so the child is killed and Unreturned raised. The child's last message is its
    result: reading stops there (a process the learner's code started may hold the pipe open
    longer). Nothing the learner's code changes reaches this process.
    """
    read_end, write_end = os.pipe()
    gc.freeze()  # the child's collections then leave the parent's objects (and pages) alone
    pid = -1
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)  # "multi-threaded, use of fork()"
            pid = os.fork()
    except OSError:  # no process to spare: the check runs here, with the alarm only
        os.close(read_end)
        os.close(write_end)
        return work()
    finally:
        if pid != 0:
            gc.unfreeze()
    if pid == 0:  # the child: compute, report, and leave without running anything of the parent's
        os.close(read_end)
        _to_parent.append(write_end)
        # The parent's streams may be a kernel's sockets, which only the parent can use.
        sys.stdout, sys.stderr = _Forwarded("out"), _Forwarded("err")
        _quiet_the_notebook()
        try:
            try:
                result = ("value", work())
            except BaseException as error:  # noqa: B036 - every outcome goes to the parent
                try:
                    result = ("error", pickle.dumps(error), "")
                except Exception:
                    result = ("error", None, f"{type(error).__name__}: {error}")
            sys.stdout.flush()
            sys.stderr.flush()
            _send(write_end, ("done", result))
        finally:
            os._exit(0)
    os.close(write_end)
    deadline, outcome, ended = None, None, False
    streams, written = {"out": sys.stdout, "err": sys.stderr}, None
    try:
        for message in _messages(read_end):
            if message is None:
                if written is not None:  # a terminal or a file shows it now, not at the end
                    streams[written].flush()
                    written = None
                if ended:  # the child is gone and the pipe is empty: it never sent its result
                    break
                ended = os.waitpid(pid, os.WNOHANG)[0] != 0  # the next silence ends the wait
                if deadline is not None and time.monotonic() > deadline[0]:
                    raise Unreturned(f"{name} did not return within {deadline[1]:g} s and could "
                                     "not be stopped, so the checker ended it: it is stuck inside "
                                     "one long call (a sum or numpy operation over a huge range, "
                                     "time.sleep, a lock?)")
            elif message[0] in streams:
                if written not in (None, message[0]):  # stdout and stderr keep their order
                    streams[written].flush()
                streams[message[0]].write(message[1])
                written = message[0]
            elif message[0] == "call":
                deadline = (time.monotonic() + message[1] + GRACE, message[1] + GRACE)
            elif message[0] == "back":
                deadline = None
            else:
                outcome = message[1]
                break
    finally:
        os.close(read_end)
        if not ended:
            if outcome is None:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
    if outcome is None:
        raise Unreturned(f"{name} ended the checker's process (os._exit, or a crash inside C code) "
                         "before the check could finish")
    if outcome[0] == "value":
        return outcome[1]
    if outcome[1] is None:
        raise RuntimeError(outcome[2])
    raise pickle.loads(outcome[1])


class GlobalRandomness:
    """Tells whether code drew from np.random's or Python's global generators (then restores them)."""

    def __enter__(self):
        self.numpy, self.python = np.random.get_state(), random.getstate()
        self.used = False
        return self

    def __exit__(self, *exc):
        now = np.random.get_state()
        self.used = (not np.array_equal(now[1], self.numpy[1]) or now[2] != self.numpy[2]
                     or random.getstate() != self.python)
        np.random.set_state(self.numpy)
        random.setstate(self.python)
        return False


def _forget(log: _Log, entry: object) -> None:
    """Take entry (that very tuple) out of the log: it turned out to be part of a coin."""
    if entry is None:
        return
    for i in range(len(log) - 1, max(len(log) - 10, 0) - 1, -1):  # it was logged just now
        if log[i] is entry:
            del log[i]
            return


class Coin(np.float64):
    """A draw of rng.random() that logs each comparison: ("coin", value, threshold, op, result).

    Scaled by a positive number (rng.random() * 100 < epsilon) it stays a coin, and logs the
    threshold in the draw's own units (epsilon / 100), so the checker sees the real probability.
    """

    log: list
    scale = 1.0
    entry = None
    """The draw int(rng.random() * n) logged, dropped if the product is compared instead."""

    def _logged(self, op, other, result):
        if np.ndim(other) == 0:  # compared with one number (not an array)
            _forget(self.log, self.entry)
            self.log.append(("coin", float(self) / self.scale, float(other) / self.scale, op,
                             bool(result)))
        return result

    # Comparisons written the other way round (epsilon > u) arrive here reflected.
    def __lt__(self, other):
        return self._logged("<", other, np.float64.__lt__(self, other))

    def __le__(self, other):
        return self._logged("<", other, np.float64.__le__(self, other))

    def __gt__(self, other):
        return self._logged(">", other, np.float64.__gt__(self, other))

    def __ge__(self, other):
        return self._logged(">", other, np.float64.__ge__(self, other))

    def __mul__(self, other):
        if (not isinstance(other, (int, float, np.integer, np.floating))
                or isinstance(other, (bool, np.bool_)) or not other > 0):
            return np.float64.__mul__(self, other)
        product = Coin(float(self) * other)
        product.log, product.scale = self.log, self.scale * float(other)
        if isinstance(other, (int, np.integer)) and other >= 1 and self.scale == 1.0:
            # int(rng.random() * n_actions) is a draw from range(n_actions): log it as one.
            product.entry = ("draw", range(int(other)), math.floor(float(self) * int(other)))
            self.log.append(product.entry)
        return product

    __rmul__ = __mul__


class DrawnInt(np.int64):
    """A draw of rng.integers that, compared with one number, is logged as a coin instead.

    rng.integers(100) < k is true with probability k / 100: the checker reads that off.
    """

    log: list
    entry: tuple
    low: int
    n: int

    def _below(self, t, inclusive):
        """How many of the n values are below t (or equal to it, if inclusive)."""
        top = math.floor(t) + 1 if inclusive else math.ceil(t)
        return min(max(top - self.low, 0), self.n)

    def _logged(self, op, other, result):
        if (np.ndim(other) == 0 and isinstance(other, (int, float, np.integer, np.floating))
                and not _checkers(sys._getframe(2))):  # the checker's own tests of an action
            _forget(self.log, self.entry)
            below = self._below(float(other), inclusive=op in ("<=", ">"))
            value = (int(self) - self.low + 0.5) / self.n
            self.log.append(("coin", value, below / self.n, "<" if op in ("<", "<=") else ">",
                             bool(result)))
        return result

    def __lt__(self, other):
        return self._logged("<", other, np.int64.__lt__(self, other))

    def __le__(self, other):
        return self._logged("<=", other, np.int64.__le__(self, other))

    def __gt__(self, other):
        return self._logged(">", other, np.int64.__gt__(self, other))

    def __ge__(self, other):
        return self._logged(">=", other, np.int64.__ge__(self, other))


class CoinArray(np.ndarray):
    """rng.random(1): one draw in an array, whose element is a Coin."""

    log: list

    def __getitem__(self, index):
        value = np.ndarray.__getitem__(self, index)
        if np.ndim(value) == 0:
            coin = Coin(value)
            coin.log = self.log
            return coin
        return value

    def item(self, *args: int) -> float:
        return self[(0,) * self.ndim] if not args else super().item(*args)


RUNAWAY = ("your code drew {n:,} random numbers without calling env.step: does the step loop call "
           "env.step(action)?")
"""What ProbeRng says when code draws too often between two steps (n: how many)."""


class ProbeRng(np.random.Generator):
    """A numpy Generator that logs coins and action draws; draws the same numbers as default_rng(seed)."""

    def __init__(self, seed: int | Sequence[int], log: _Log | None = None,
                 max_draws_between_steps: int = 10_000, runaway: str = RUNAWAY):
        super().__init__(np.random.PCG64(seed))
        self.log = [] if log is None else log
        self.max_draws, self.draws = max_draws_between_steps, 0
        self.runaway = runaway
        self.inside = 0  # > 0 while a method's own calls (choice calls integers) must not log

    def _count(self):
        self.draws += 1
        if self.draws > self.max_draws:
            halt(self.runaway.format(n=self.max_draws))

    def _coin(self, value):
        self._count()
        coin = Coin(value)
        coin.log = self.log
        return coin

    def random(self, size: _Size = None, dtype: npt.DTypeLike = np.float64,
               out: np.ndarray | None = None) -> float | np.ndarray:
        value = super().random(size, dtype, out)
        if self.inside:
            return value
        if out is None and size is None:
            return self._coin(value)
        if out is None and np.size(value) == 1:  # rng.random(1)[0]
            self._count()
            value = value.view(CoinArray)
            value.log = self.log
        return value

    def uniform(self, low: float = 0.0, high: float = 1.0, size: _Size = None) -> float | np.ndarray:
        value = super().uniform(low, high, size)
        return self._coin(value) if size is None and (low, high) == (0.0, 1.0) else value

    def binomial(self, n: int, p: float, size: _Size = None) -> int | np.ndarray:
        value = super().binomial(n, p, size)
        if size is None and n == 1:  # a coin that is 1 with probability p
            self._count()
            self.log.append(("coin", 0.0, float(p), "bin", bool(value)))
        return value

    def _drew(self, options, value):
        self._count()
        self.log.append(("draw", options, int(value)))

    def integers(self, low: int, high: int | None = None, size: _Size = None,
                 dtype: npt.DTypeLike = np.int64, endpoint: bool = False) -> int | np.ndarray:
        value = super().integers(low, high, size, dtype, endpoint)
        if not self.inside and (size is None or np.size(value) == 1):  # also rng.integers(n, size=1)[0]
            low, high = (0, low) if high is None else (low, high)
            options = range(int(low), int(high) + endpoint)
            self._drew(options, value if size is None else np.ravel(value)[0])
            if size is None and np.ndim(value) == 0 and np.dtype(dtype) == np.int64:
                value = DrawnInt(value)
                value.log, value.entry = self.log, self.log[-1]
                value.low, value.n = options.start, len(options)
        return value

    def choice(self, a: int | npt.ArrayLike, size: _Size = None, replace: bool = True,
               p: npt.ArrayLike | None = None, axis: int = 0, shuffle: bool = True) -> Any:
        self.inside += 1
        try:
            value = super().choice(a, size, replace, p, axis, shuffle)
        finally:
            self.inside -= 1
        if p is not None and size is None and np.size(a) == 2:
            # choice([True, False], p=[epsilon, 1 - epsilon]): a coin, true with that probability
            options = list(range(int(a))) if np.ndim(a) == 0 else list(np.ravel(a))
            truthy = sum(float(w) for o, w in zip(options, np.ravel(p)) if bool(o))
            self._count()
            self.log.append(("coin", 0.0, truthy, "bin", bool(value)))
            return value
        if (size is None or np.size(value) == 1) and np.ndim(a) <= 1:
            options = range(int(a)) if np.ndim(a) == 0 else tuple(np.asarray(a).ravel().tolist())
            self._drew(options, value if size is None else np.ravel(value)[0])
        return value


    def permutation(self, x: int | npt.ArrayLike, axis: int = 0) -> np.ndarray:
        self.inside += 1
        try:
            value = super().permutation(x, axis)
        finally:
            self.inside -= 1
        if isinstance(x, (int, np.integer)) and int(x) > 0:  # rng.permutation(n)[0]
            self._drew(range(int(x)), value[0])
        return value


class _WatchedSpace(gym.spaces.Discrete):
    """The action space the learner sees: sample() works, and is logged."""

    def __init__(self, n, log):
        super().__init__(n)
        self.log = log

    def sample(self, *args, **kwargs):
        self.log.append(("sample",))
        return super().sample(*args, **kwargs)


@dataclass
class Episode:
    """One reset and the steps after it."""

    seed: object
    start: int
    steps: list = field(default_factory=list)
    """(state, action, reward, new_state, terminated, truncated) of each step."""
    ended: str = ""
    """"terminated" or "truncated" once the env said so."""
    after_end: int = 0
    """Steps taken after the episode had ended."""


NO_CAP = ("an episode ran past max_steps={max_steps} without ending: cap the step loop, "
          "for step in range(max_steps), as {world} may never end on its own")
NO_BREAK = ("you kept calling env.step after the episode had ended ({ended}): break out of the "
            "step loop when terminated or truncated")
NO_BREAK_TRUNCATED = ("you kept calling env.step after the episode was truncated: break when "
                      "terminated *or* truncated (your loop stops only when terminated)")
OFF_BY_ONE = ("episode {episode} took {steps} steps, one more than max_steps={max_steps}: the "
              "step loop is off by one; for step in range(max_steps) takes max_steps steps")
ONE_RESET = ("env.reset() was called once for {episodes} episodes: reset at the start of every "
             "episode, inside the episode loop")
TOO_MANY_RESETS = ("env.reset() was called more than once per episode ({episodes} episodes): "
                   "reset once, at the start of each episode, not inside the step loop")


class WatchedEnv(gym.Wrapper):
    """Logs resets and steps, and stops a loop that runs past max_steps, an episode's end or n_episodes."""

    def __init__(self, env: gym.Env, max_steps: int, n_episodes: int, seed: int,
                 log: _Log | None = None, rng: ProbeRng | None = None):
        super().__init__(env)
        env.reset(seed=seed)  # fixes the env's random stream whatever seeds the learner passes
        self.log = [] if log is None else log
        self.rng = rng
        self.max_steps, self.n_episodes = max_steps, n_episodes
        self.action_space = _WatchedSpace(env.action_space.n, self.log)
        self.action_space.seed(seed)
        self.world = env.spec.id if env.spec else "this world"
        self.episodes: list[Episode] = []
        self.steps = 0
        self.stopped = ""
        """Why the loop was stopped, kept in case the learner's code swallowed the Stop."""

    def _stop(self, message: str) -> NoReturn:
        self.stopped = self.stopped or message
        halt(self.stopped)

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[int, dict[str, Any]]:
        if self.stopped:
            self._stop(self.stopped)
        if self.episodes and self.episodes[-1].after_end and self.no_break():
            self._stop(self.no_break())
        if len(self.episodes) >= self.n_episodes:
            self._stop(TOO_MANY_RESETS.format(episodes=self.n_episodes))
        state, info = self.env.reset(seed=seed, options=options)
        self.episodes.append(Episode(seed, int(state)))
        self.log.append(("reset", len(self.episodes) - 1))
        return state, info

    def no_break(self, final: bool = False) -> str:
        """What the loop's missing break is, once the steps taken tell it (final: tell it now)."""
        ends = {(e.ended, bool(e.after_end)) for e in self.episodes}
        if ("terminated", True) in ends or (final and ("truncated", True) in ends
                                            and ("terminated", False) not in ends):
            ended = "terminated" if ("terminated", True) in ends else "truncated"
            return NO_BREAK.format(ended=ended)
        if ("truncated", True) in ends and ("terminated", False) in ends:
            return NO_BREAK_TRUNCATED
        return ""

    def step(self, action: int | np.integer
             ) -> tuple[int, SupportsFloat, bool, bool, dict[str, Any]]:
        if self.stopped:
            self._stop(self.stopped)
        if not self.episodes:
            self._stop("call env.reset() before the first env.step")
        if not isinstance(action, (int, np.integer)) or not 0 <= action < self.action_space.n:
            hint = (" (np.argmax(Qtable) gives a flat index into the whole table: the best "
                    "action of a state is np.argmax(Qtable[state]))"
                    if isinstance(action, (int, np.integer)) and action > 0 else
                    " (np.max gives the best value; np.argmax the best action)"
                    if isinstance(action, (float, np.floating)) else "")
            self._stop(f"env.step got the action {action!r}; the actions are the whole numbers "
                       f"0 to {self.action_space.n - 1}{hint}")
        episode = self.episodes[-1]
        if len(episode.steps) >= self.max_steps:
            # One step past max_steps is let through: range(max_steps + 1) is told as off by one.
            if not episode.ended:
                if len(episode.steps) > self.max_steps:
                    self._stop(NO_CAP.format(max_steps=self.max_steps, world=self.world))
            elif self.steps >= self.n_episodes * self.max_steps:
                self._stop(NO_BREAK.format(ended=episode.ended) + ", and reset at the start of "
                           "every episode")
        state = episode.steps[-1][3] if episode.steps else episode.start
        new_state, reward, terminated, truncated, info = self.env.step(int(action))
        if episode.ended:
            episode.after_end += 1
        elif terminated or truncated:
            episode.ended = "terminated" if terminated else "truncated"
        episode.steps.append((state, int(action), float(reward), int(new_state), bool(terminated),
                              bool(truncated)))
        self.log.append(("step", len(self.episodes) - 1, len(episode.steps) - 1))
        self.steps += 1
        if self.rng is not None:
            self.rng.draws = 0
        return new_state, reward, terminated, truncated, info


@dataclass
class Decision:
    """How one action was chosen: the coins flipped and the numbers drawn since the step before."""

    action: object
    """What the code chose: an action, or whatever a wrong answer returned."""
    coins: list
    """(value, threshold, op, result) of each coin, in order."""
    draws: list
    """(options, value, came after the last coin) of each draw; options is a range or a tuple."""

    def drawn(self, action: object) -> bool:
        """True if a draw produced this action."""
        return any(value == action for _, value, _ in self.draws)

    @classmethod
    def from_log(cls, events: Sequence[tuple[Any, ...]], action: object) -> Decision:
        """The Decision that chose action, from the coins and draws logged while choosing it."""
        coins = [e[1:] for e in events if e[0] == "coin"]
        last_coin = max((i for i, e in enumerate(events) if e[0] == "coin"), default=len(events))
        draws = [(e[1], e[2], i > last_coin) for i, e in enumerate(events) if e[0] == "draw"]
        return cls(action, coins, draws)


def decisions(log: _Log, episodes: Sequence[Episode]) -> dict[tuple[int, int], Decision]:
    """{(episode, step): Decision} from a log: what happened between one step and the next.

    A choice made after the last step of an episode is never used, so a reset drops it.
    """
    out, since = {}, 0
    for i, event in enumerate(log):
        if event[0] == "step":
            e, t = event[1], event[2]
            out[e, t] = Decision.from_log(log[since:i], episodes[e].steps[t][1])
        if event[0] in ("step", "reset"):
            since = i + 1
    return out


def explored(d: Decision, greedy: Collection[int], n_actions: int) -> bool | None:
    """True/False when the action surely was/was not a random one; None when it cannot be told.

    greedy: the actions with the highest value in the state the action was chosen for. A draw
    among greedy actions only (not all actions) breaks a tie: it is not exploring.
    """
    a = d.action
    if len(greedy) >= n_actions and d.draws:
        return None  # every action is greedy: a draw may be exploring or breaking the tie
    d = without_ties(d, greedy, n_actions)
    if any(after and value == a for _, value, after in d.draws):
        return True
    if d.draws and not d.coins:  # drew without a coin: a random action every time
        return True if d.draws[-1][1] == a else (False if a in greedy else None)
    drawn_first = any(value == a for _, value, _ in d.draws)
    if a not in greedy:
        return True if drawn_first else None
    return None if drawn_first else False


def without_ties(d: Decision, greedy: Collection[int], n_actions: int) -> Decision:
    """d without its draws among some of the greedy actions (random tie-breaking)."""
    def tie(options):
        return set(options) <= set(greedy) and len(set(options)) < n_actions
    return Decision(d.action, d.coins, [x for x in d.draws if not tie(x[0])])


def explore_probabilities(ds: Sequence[Decision], labels: Sequence[bool | None]
                          ) -> tuple[list[float | None], int]:
    """Per decision, the probability its code gave to exploring, read off its last coin (or None).

    Code may explore when its comparison is true (rng.random() < epsilon) or when it is false
    (rng.random() > epsilon: exploit); the direction is the one that agrees with the decisions
    whose outcome is known. Also returns how many of those disagree with it (0 for sound code).
    """
    wrong = {True: 0, False: 0}
    for d, label in zip(ds, labels):
        if label is not None and d.coins:
            result = d.coins[-1][3]
            wrong[True] += label != result
            wrong[False] += label == result
    when_true = wrong[True] <= wrong[False]
    probabilities = []
    for d, label in zip(ds, labels):
        if not d.coins:
            probabilities.append(None if label is None else float(label))
            continue
        _, threshold, op, _ = d.coins[-1]
        p_true = min(max(threshold, 0.0), 1.0)
        p_true = 1 - p_true if op == ">" else p_true
        probabilities.append(p_true if when_true else 1 - p_true)
    return probabilities, wrong[when_true]
