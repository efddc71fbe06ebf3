"""What every checker shares: its error, calling the learner's code, and naming a mistake."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .mistakes import CRASHES
from .probes import Stop, run_limited
from .progress import record_pass

TIME_LIMIT = 3.0
"""Seconds a learner's function may run before the checker stops it (every case takes far less)."""


class ExerciseError(AssertionError):
    """A failed check; its message says what to fix."""

    def _render_traceback_(self):
        # IPython calls this instead of printing a traceback.
        return [f"\x1b[31m✗ {self.args[0]}\x1b[0m"]


def passed(name: str, detail: str = "") -> None:
    """Say that name passed its check, and record it in the learner's progress."""
    print(f"✓ {name} is correct{': ' + detail if detail else ''}")
    record_pass(name)


class Crash(str):
    """A crash of the learner's code kept as a result: compares equal to its exception's name."""

    def __new__(cls, err, message):
        crash = super().__new__(cls, type(err).__name__)
        crash.message = message
        return crash


def call(fn: Callable[..., object], *args: object, seconds: float | None = None,
         crashes: bool = False, stuck: Callable[[], str] | None = None) -> object:
    """Call the learner's fn; 'not written yet', crashes and runaway code become ExerciseError.

    With crashes=True a crash is returned as a Crash instead, so it can be compared with the
    crashes of known mistakes. stuck(), if given, says more precisely why code ran too long
    ("" when it cannot tell).
    """
    name = getattr(fn, "__name__", "your function")
    seconds = TIME_LIMIT if seconds is None else seconds
    try:
        return run_limited(lambda: fn(*args), seconds,
                           lambda: f"{name} was stopped after {seconds:g} s" + (
                               (stuck and stuck()) or ": a loop that never ends? Every loop needs "
                               "a cap (for step in range(max_steps)) or a break"))
    except NotImplementedError:
        raise ExerciseError(f"{name} is not written yet: replace `raise NotImplementedError` "
                            "with your code, run its cell, then run this check again.") from None
    except Stop as stop:
        raise ExerciseError(str(stop)) from None
    except ExerciseError:
        raise
    except Exception as err:  # the learner's bug, shown in one line
        hint = next((h for pattern, h in CRASHES if pattern in str(err)), "")
        message = f"calling {name} raised {type(err).__name__}: {err}" + (f" ({hint})" if hint else "")
        if crashes:
            return Crash(err, message)
        raise ExerciseError(message) from None


def number(value: object) -> float | None:
    """value as a float, or None when it is not one number."""
    if isinstance(value, (bool, np.bool_)) or value is None:
        return None
    try:
        return float(np.asarray(value, dtype=float).item())
    except (TypeError, ValueError):
        return None


def real(value: object) -> float | None:
    """value as a float if it is one real number (a float, an int, a numpy scalar), else None.

    Stricter than number(): a tuple, a list, a 1-element array, a str or a bool is refused, as
    the code that uses the result (epsilon_greedy, a training loop) would fail on them.
    """
    if isinstance(value, (bool, np.bool_)) or value is None:
        return None
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if (isinstance(value, np.ndarray) and value.ndim == 0
            and np.issubdtype(value.dtype, np.number) and not np.iscomplexobj(value)):
        return float(value)  # np.where(...) on scalars gives a 0-d array: it is one number
    return None


def not_a_number(value: object, what: str) -> str:
    """The message for a result that should have been one number but is value."""
    kind = type(value).__name__
    hint = {"tuple": " (a trailing comma after return makes a tuple)",
            "ndarray": " (an array, even of one element: return float(...) or the element itself)",
            "str": " (a string: return the number, not its text)",
            "bool": " (True/False is a comparison's result, not a number)",
            "NoneType": " (nothing: is `return` missing?)"}.get(kind, "")
    return f"return {what} as one number (a float); got a {kind}, {value!r}{hint}"


def show(want: object, got: object) -> tuple[str, str]:
    """want and got as text with as many digits as it takes to see they differ, and got's type."""
    w, g = number(want), number(got)
    if w is None or g is None:
        return repr(want), repr(got)
    for digits in (4, 6, 9, 12, 17):
        ws, gs = f"{w:.{digits}g}", f"{g:.{digits}g}"
        if ws != gs:
            break
    kind = getattr(got, "dtype", None)
    if kind is not None and kind != np.float64:
        gs += f" (a {kind}: compute in float64, Python's floats, for full precision)"
    return ws, gs


def close(a: object, b: object) -> bool:
    """Equal up to rounding: numbers, arrays, None, or tuples of these."""
    if isinstance(a, tuple) or isinstance(b, tuple):
        return (isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b)
                and all(close(x, y) for x, y in zip(a, b)))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (np.shape(a) == np.shape(b)
                and bool(np.allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True)))
    if isinstance(a, str) or isinstance(b, str) or a is None or b is None:
        return a == b
    x, y = number(a), number(b)
    return x is not None and y is not None and (math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-12)
                                                or (math.isnan(x) and math.isnan(y)))


def name_mistake(got: list[object], want: list[object], variants: list[tuple[str, list[object]]],
                 same: Callable[[object, object], bool | tuple[bool, ...]] = close,
                 share: float = 0.0) -> str | None:
    """The message of the known mistake that reproduces the learner's results, or None.

    got, want: the learner's and the reference's result on each case; variants: [(message,
    results on each case)]. same(a, b) compares two results, or gives a tuple comparing their
    parts (most important first). A variant names the mistake when it reproduces the learner
    fully on at least two cases where the reference does not (and on at least `share` of them:
    1.0 where results are few values a coincidence could hit); the one reproducing most wins,
    then the one that also agrees on most of the other cases.
    """
    def parts(a, b):
        result = same(a, b)
        return result if isinstance(result, tuple) else (result,)

    wrong = [i for i, (g, w) in enumerate(zip(got, want)) if not all(parts(g, w))]
    right = [i for i in range(len(got)) if i not in wrong]
    needed = max(2, math.ceil(share * len(wrong)))
    best, best_score = None, None
    for message, results in variants:
        matches = [parts(got[i], results[i]) for i in wrong]
        # Ties go to the variant that also agrees with the learner where the learner is right:
        # two coincidental matches must not outweigh one that explains every case.
        agrees = sum(all(parts(got[i], results[i])) for i in right)
        score = (sum(all(m) for m in matches), agrees, *map(sum, zip(*matches)))
        if score[0] >= needed and (best_score is None or score > best_score):
            best, best_score = message, score
    return best


def outcome(fn: Callable[..., object], *args: object) -> object:
    """fn(*args), or the name of the exception it raised (so wrong variants can crash too)."""
    try:
        return fn(*args)
    except Exception as err:
        return type(err).__name__
