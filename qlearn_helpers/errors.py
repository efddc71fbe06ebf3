"""The package's one error type and the checks every public function makes of its inputs.

Like Gymnasium's error.py, this is the ground floor: it imports nothing of the package.
Checks run once, where a public call begins (train, evaluate_agent, Config, make_env), never
at every step: the functions of tabular.py trust what they are given.
"""

from __future__ import annotations

import math
import numbers
import reprlib

import numpy as np
from gymnasium import spaces


class QLearnError(ValueError):
    """Something the caller can fix: the message names the parameter, what is allowed and what was given."""


_BRIEF = reprlib.Repr()
_BRIEF.maxtuple = _BRIEF.maxlist = _BRIEF.maxarray = 8
_BRIEF.maxstring = _BRIEF.maxother = 80


def brief(value: object) -> str:
    """repr(value) cut to about 80 characters, so that a message never echoes a huge input whole."""
    return _BRIEF.repr(value)


def _is_number(value, integer):
    """True for a finite real number (a whole one if integer); never overflows on huge ints."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return False
    if isinstance(value, numbers.Integral):
        return True
    return math.isfinite(value) and (not integer or float(value).is_integer())


def check_range(name: str, value: object, low: float, high: float, *, low_open: bool = False,
                integer: bool = False) -> int | float:
    """Return value (as int or float) if it is finite and low <(=) value <= high, else raise QLearnError."""
    kind = "an integer" if integer else "a finite number"
    if not _is_number(value, integer):
        raise QLearnError(f"{name} must be {kind}, got {value!r}")
    too_low = value <= low if low_open else value < low
    if too_low or value > high:
        if high == math.inf:
            allowed = f"{kind} {'>' if low_open else '>='} {low}"
        else:
            allowed = f"in {'(' if low_open else '['}{low:,}, {high:,}]"
            allowed = f"an integer {allowed}" if integer else allowed
        raise QLearnError(f"{name} must be {allowed}, got {value!r}")
    return int(value) if integer else float(value)


def check_env(env: object, name: str = "env") -> object:
    """env itself if it has Discrete observations and actions (a Q-table fits it), else QLearnError."""
    obs, act = getattr(env, "observation_space", None), getattr(env, "action_space", None)
    if not (isinstance(obs, spaces.Discrete) and isinstance(act, spaces.Discrete)):
        found = (f"one with {obs} observations and {act} actions" if obs is not None
                 else type(env).__name__)
        raise QLearnError(f"{name} must be an environment with Discrete observations and actions, "
                          f"such as make_env('CliffWalking-v1'), got {found}")
    return env


def check_q_table(Qtable: object, env: object, name: str = "Qtable", stacked: bool = False) -> np.ndarray:
    """Qtable itself, if it is a finite float array of env's shape (runs x that shape, if stacked).

    An integer table would truncate every update, and a NaN or inf cell would poison every
    value that bootstraps from it: both are refused.
    """
    check_env(env)
    expected = (int(env.observation_space.n), int(env.action_space.n))
    if not isinstance(Qtable, np.ndarray):
        raise QLearnError(f"{name} must be a numpy array (initialize_q_table makes one), "
                          f"got {type(Qtable).__name__}")
    if Qtable.ndim != 2 + stacked or Qtable.shape[-2:] != expected:
        want = f"(runs, {expected[0]}, {expected[1]})" if stacked else f"{expected}"
        world = env.spec.id if getattr(env, "spec", None) else env
        raise QLearnError(f"{name} must have shape {want} (states, actions) for {world}, got {Qtable.shape}")
    if not np.issubdtype(Qtable.dtype, np.floating):
        raise QLearnError(f"{name} must hold floats (np.zeros makes them), got dtype {Qtable.dtype}: "
                          "an integer table would round every update away")
    if not np.isfinite(Qtable).all():
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(Qtable))[0])
        raise QLearnError(f"{name} must be finite, but {name}{list(bad)} is {Qtable[bad]}")
    return Qtable
