"""The capstone's two worlds, pinned: their ids, options and a fingerprint of their model.

A grade is only as good as the world it is computed on. Each world is made from its pinned id
and options (never from what a registry entry says today), and its transition table must hash
to the fingerprint below, or nothing is graded: code that changed Gymnasium's registry, or
another Gymnasium whose world differs, is named in one line instead of graded on.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from ..config import Config
from ..errors import QLearnError
from ..transitions import Transitions, transition_table
from ..worlds import make_env

PASS_SHARE = 0.95
"""A share of the best possible at or above this passes."""
RUNS = 5
"""Runs of the learner's recipe that every check trains; the median run's share is the grade."""
EVAL_EPISODES = 1_000
"""Greedy episodes of the sampled estimate that stands beside the exact return."""


@dataclass(frozen=True)
class CapstoneWorld:
    """A capstone world: how to make it, the step cap it is graded within, and its floor."""

    name: str
    env_id: str
    env_kwargs: dict
    """The world's options, always passed: a registry entry changed since cannot alter them."""
    weather: str
    """What makes its moves uncertain, in a word or two."""
    fingerprint: str
    """The first 16 hex digits of the SHA-256 of its transition table (model_fingerprint)."""
    max_steps: int
    """The world's own step cap (its TimeLimit): grades count at most this many steps."""
    floor: float
    """The return of an episode that achieves nothing and runs out the clock: a share of 0."""
    floor_means: str
    reached: Callable[[np.ndarray, np.ndarray, int], np.ndarray] = field(repr=False)
    """reached(returns, lengths, max_steps): which training episodes reached the goal."""
    goal: str = "the goal"


CAPSTONE_WORLDS = {w.name: w for w in [
    CapstoneWorld("FrozenLake8x8", "FrozenLake8x8-v1", {"map_name": "8x8", "is_slippery": True},
                  "slippery", "871fafe68f25702b", 200, 0.0, "never reaching the goal",
                  lambda returns, lengths, cap: returns > 0),
    # Rain makes a move go sideways one time in five: the dry Taxi is solved by Config's defaults.
    # A Taxi episode ends before the cap only by a delivery.
    CapstoneWorld("Taxi", "Taxi-v4", {"is_rainy": True, "rainy_probability": 0.8, "fickle_passenger": False},
                  "rainy", "05a0497c691811f7", 200, -200.0,
                  "200 steps at -1 without a delivery or a wrong pick-up or drop-off",
                  lambda returns, lengths, cap: lengths < cap, goal="a delivery"),
]}
"""Name -> CapstoneWorld: the slippery 8 x 8 lake and the rainy Taxi."""


def capstone_world(config: Config) -> CapstoneWorld:
    """The capstone world config trains on; QLearnError for any other env_id."""
    for world in CAPSTONE_WORLDS.values():
        if config.env_id == world.env_id:
            return world
    ids = ", ".join(w.env_id for w in CAPSTONE_WORLDS.values())
    raise QLearnError(f"config.env_id must be one of the capstone's worlds, {ids}; got {config.env_id!r}")


def model_fingerprint(transitions: Transitions) -> str:
    """16 hex digits that change whenever any probability, next state, reward, end or start changes."""
    digest = hashlib.sha256()
    for part in (np.round(transitions.prob, 12), transitions.next_state.astype(np.int64),
                 np.round(transitions.reward, 12), transitions.terminated.astype(bool),
                 np.round(transitions.start, 12)):
        digest.update(str(part.shape).encode() + np.ascontiguousarray(part).tobytes())
    return digest.hexdigest()[:16]


def capstone_env(world: CapstoneWorld) -> tuple[gym.Env, Transitions]:
    """The world made from its pinned id and options, and its model; QLearnError if the model differs."""
    try:
        env = make_env(world.env_id, **world.env_kwargs)
    except QLearnError as err:
        raise QLearnError(f"the capstone's {world.name} is {world.env_id} with {world.env_kwargs}, which "
                          f"this gymnasium ({gym.__version__}) cannot make ({err}); it needs gymnasium "
                          "1.3 or newer") from None
    env.close()
    transitions = transition_table(env)
    if model_fingerprint(transitions) != world.fingerprint:
        raise QLearnError(f"{world.env_id} here is not the capstone's {world.name}: its model hashes to "
                          f"{model_fingerprint(transitions)}, not {world.fingerprint}. Code that changed "
                          "gymnasium's worlds (restart the kernel), or a gymnasium whose world differs "
                          f"({gym.__version__}), would do that; nothing was graded")
    return env, transitions


def percent(share: float) -> str:
    """A share in per cent, rounded down: 99.96 % shows as 99.9 %, so 100.0 % means the best itself."""
    return f"{math.floor(round(1000 * share, 6)) / 10:.1f} %"


def share_of_best(value: float, world: CapstoneWorld, best: float) -> float:
    """(value - floor) / (best - floor): 0 for running out the clock, 1 for the best possible."""
    return (value - world.floor) / (best - world.floor)
