"""Signals, Ctrl-C and streams: what lets the command stop cleanly and never die of its own output."""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                     if hasattr(signal, name))
"""Signals that stop the command the way Ctrl-C does (Windows has no SIGHUP)."""


class Stopped(KeyboardInterrupt):
    """SIGINT, SIGTERM or SIGHUP, raised wherever the program was; train() stops early on each."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class Signals:
    """While active, STOP_SIGNALS raise Stopped, except inside `held()`, where they wait.

    On leaving, the previous handlers come back; with restore=False the signals are
    ignored instead, so a late Ctrl-C cannot break the exit of a program that is done.
    """

    def __init__(self, restore: bool = True):
        self.received = []
        self.restore = restore
        self._holding = 0
        self._saved = {}

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for signum in STOP_SIGNALS:
                self._saved[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc):
        for signum, handler in self._saved.items():
            signal.signal(signum, handler if self.restore else signal.SIG_IGN)

    def _handle(self, signum, frame):
        self.received.append(signum)
        if not self._holding:
            raise Stopped(signum)

    @contextmanager
    def held(self) -> Iterator[None]:
        """A signal that comes inside is raised at the end, so a file is never left half written."""
        self._holding += 1
        before = len(self.received)
        try:
            yield
        finally:
            self._holding -= 1
        if not self._holding and len(self.received) > before:
            raise Stopped(self.received[-1])

    def settle(self) -> None:
        """From now on signals are only counted: the command is already on its way out."""
        self._holding += 1


class UnfailingStream:
    """A text stream whose messages are dropped when it cannot be written (a closed pipe, a full disk).

    Each write is flushed at once, so a failure shows where it happens; after one, the
    stream's file descriptor points at os.devnull, so that Python's own flush at exit
    does not fail again. Everything else is the wrapped stream's.
    """

    def __init__(self, stream: TextIO):
        self.stream = stream

    def __getattr__(self, name):
        return getattr(self.stream, name)

    def write(self, text: str) -> int:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):  # ValueError: the stream was closed
            self._silence()
        return len(text)

    def flush(self) -> None:
        try:
            self.stream.flush()
        except (OSError, ValueError):
            self._silence()

    def _silence(self):
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self.stream.fileno())
            os.close(devnull)
            self.stream.flush()  # what was buffered goes nowhere
        except (OSError, ValueError, AttributeError):
            pass  # a stream without a descriptor (a notebook's): nothing to flush at exit


def quiet_interrupts() -> None:
    """Make an uncaught Ctrl-C print one line instead of a traceback (for the commands' start-up).

    A Ctrl-C inside some imports comes out as another error caused by it (numpy turns it
    into an ImportError), or one that does not even keep it as its cause (an extension
    module that cannot import datetime): once a SIGINT has come, that too is one line,
    and exit status 130.
    """
    previous, received = sys.excepthook, []

    def interrupt(signum, frame):
        received.append(signum)
        raise KeyboardInterrupt

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, interrupt)

    def hook(kind, value, traceback):
        error = value
        while error is not None and not isinstance(error, KeyboardInterrupt):
            error = error.__cause__ or error.__context__
        if error is None and not received:
            previous(kind, value, traceback)
            return
        try:
            print("interrupted while starting; nothing done", file=sys.stderr, flush=True)
        except (OSError, ValueError):
            pass
        if not isinstance(value, KeyboardInterrupt):
            os._exit(130)  # as for Ctrl-C itself, not 1 as for the error it turned into

    sys.excepthook = hook
