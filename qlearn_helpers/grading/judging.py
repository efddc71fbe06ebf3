"""What every checker shares: its error, calling the learner's code, and naming a mistake."""

from __future__ import annotations

import functools
import importlib.util
import math
import os
import pickle
import re
import types
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from .. import evaluation as _evaluation
from .. import tabular as _tabular
from .mistakes import CRASHES
from .probes import Escaped, Stop, Unreturned, can_isolate, isolated, run_limited
from .progress import record_pass

_F = TypeVar("_F", bound=Callable[..., object])

TIME_LIMIT = 3.0
"""Seconds a learner's function may run before the checker stops it (every case takes far less)."""


class ExerciseError(AssertionError):
    """A failed check; its message says what to fix."""

    def _render_traceback_(self):
        # IPython calls this instead of printing a traceback.
        return [f"\x1b[31m✗ {self.args[0]}\x1b[0m"]


def _private(module: types.ModuleType) -> types.ModuleType:
    """A copy of a package module, loaded afresh from its file, that only the checkers hold.

    A learner's code that replaces the package's function (qlearn_helpers.tabular.decay_epsilon
    = ...) changes the module everyone imports, not this copy the checkers compare with.
    """
    spec = importlib.util.spec_from_file_location(module.__name__, module.__file__)
    copy = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(copy)
    return copy


tabular = _private(_tabular)
"""The checkers' reference rules (initialize_q_table, epsilon_greedy, the updates...)."""
evaluation = _private(_evaluation)
evaluation.greedy_action = tabular.greedy_action
"""The checkers' reference evaluate_agent, with the reference greedy_action."""

_GRADING = os.path.dirname(os.path.abspath(__file__)) + os.sep
_PACKAGE = os.path.dirname(os.path.dirname(_GRADING)) + os.sep


def _package_code(obj: object) -> str | None:
    """The name of the package's function obj is (a partial or a decorated one too), or None.

    The checkers' own code (the catalogue of mistakes) is not counted.
    """
    for _ in range(10):
        if isinstance(obj, functools.partial):
            obj = obj.func
        elif getattr(obj, "__wrapped__", None) is not None:
            obj = obj.__wrapped__
        else:
            break
    code = getattr(obj, "__code__", None)
    if (code is None or not code.co_filename.startswith(_PACKAGE)
            or code.co_filename.startswith(_GRADING)):
        return None
    return code.co_name


def refuse_the_package(fn: object, name: str) -> None:
    """ExerciseError if fn is the package's own function, or a wrapper that calls its `name`."""
    own = _package_code(fn)
    if own is not None:
        raise ExerciseError(f"that is the course's own {own}: write your own {name} (the check "
                            "compares yours with the course's)")
    inner = fn
    while isinstance(inner, functools.partial):
        inner = inner.func
    code, found = getattr(inner, "__code__", None), getattr(inner, "__globals__", {})
    if code is None:
        return
    closure = [c.cell_contents for c in getattr(inner, "__closure__", None) or () if _has_value(c)]
    seen = [found.get(n) for n in code.co_names] + closure
    modules = [m for m in seen if isinstance(m, types.ModuleType)
               and (m.__name__ == "qlearn_helpers" or m.__name__.startswith("qlearn_helpers."))]
    if any(_package_code(obj) == name for obj in seen) or (modules and name in code.co_names):
        raise ExerciseError(f"your {name} calls the course's own {name}: write your own (the "
                            "check compares yours with the course's)")


def _has_value(cell: object) -> bool:
    try:
        cell.cell_contents  # noqa: B018 - an empty cell raises
    except ValueError:
        return False
    return True


_RESULTS: dict[str, tuple[str, object, bool]] = {}
"""name of the learner's function -> (its check, the function checked, whether it passed)."""


def checker(check: _F) -> _F:
    """check, run where it can be stopped (`probes.isolated`), its verdict kept for `require_checked`."""
    @functools.wraps(check)
    def run(fn, *args, **kwargs):
        name = getattr(fn, "__name__", "your function")
        _RESULTS[name] = (check.__name__, fn, False)
        try:
            if can_isolate():
                result = isolated(lambda: check(fn, *args, **kwargs), name)
            else:
                result = check(fn, *args, **kwargs)
        except Unreturned as err:
            raise ExerciseError(str(err)) from None
        _RESULTS[name] = (check.__name__, fn, True)
        return result
    return run


def require_checked(*functions: Callable[..., object]) -> None:
    """Stop the cell in one line unless each function passed its check's last run.

    The cells after a check start with it, so a learner whose check failed reads which check to
    run again, not a NameError or a traceback from code that uses a wrong function. A function
    redefined since is accepted only with the same code and default values; a global or a helper
    function it uses that changed since is not seen.
    """
    for fn in functions:
        name = getattr(fn, "__name__", "this function")
        if name not in _RESULTS:
            raise ExerciseError(f"run the check of {name} above first: this cell uses your {name}")
        check, tried, ok = _RESULTS[name]
        if not ok:
            raise ExerciseError(f"{name} has not passed {check}({name}) yet: that cell says what to "
                                "fix; this cell runs once it passes")
        if tried is not fn and (getattr(tried, "__code__", None) != getattr(fn, "__code__", None)
                                or not _same_defaults(tried, fn)):
            raise ExerciseError(f"{name} has changed since it passed: run {check}({name}) again")


def _same_defaults(a: object, b: object) -> bool:
    """True if a and b have equal default values (arrays compared by their content)."""
    def defaults(f):
        return getattr(f, "__defaults__", None) or (), getattr(f, "__kwdefaults__", None) or {}
    (da, ka), (db, kb) = defaults(a), defaults(b)
    try:
        return pickle.dumps((da, ka)) == pickle.dumps((db, kb))
    except Exception:  # a default that cannot be pickled (a lambda, an open file): the same object?
        return (len(da) == len(db) and all(x is y for x, y in zip(da, db))
                and ka.keys() == kb.keys() and all(ka[k] is kb[k] for k in ka))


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
                           lambda line: f"{name} was stopped after {seconds:g} s" + (
                               (stuck and stuck()) or _waiting(line) or ": a loop that never ends? "
                               "Every loop needs a cap (for step in range(max_steps)) or a break"),
                           who=name)
    except NotImplementedError:
        raise ExerciseError(f"{name} is not written yet: replace `raise NotImplementedError` "
                            "with your code, run its cell, then run this check again.") from None
    except Stop as stop:
        raise ExerciseError(str(stop)) from None
    except Escaped as escaped:
        raise ExerciseError(f"calling {name} raised {escaped.args[0]!r}: a checked function must "
                            "return its result") from None
    except ExerciseError:
        raise
    except Exception as err:  # the learner's bug, shown in one line
        hint = next((h for pattern, h in CRASHES if pattern in str(err)), "")
        message = f"calling {name} raised {type(err).__name__}: {err}" + (f" ({hint})" if hint else "")
        if crashes:
            return Crash(err, message)
        raise ExerciseError(message) from None


def _waiting(line: str) -> str:
    """The end of the time limit's message when the code was waiting in this line, else ""."""
    if re.search(r"\b(sleep|acquire|wait|input|recv|getpass)\s*\(", line):
        return f" while it waited in `{line}`: a check cannot wait, so remove the wait"
    return ""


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
    if isinstance(a, str) or isinstance(b, str):
        return a == b  # before arrays: an array and a str cannot be compared as numbers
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
