"""Cutting a continuous observation into bins, so that a Q-table has one row per cell (chapter 12)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .config import MAX_CELLS
from .errors import QLearnError, brief, check_range

CARTPOLE_RANGES = ((-2.4, 2.4), (-2.0, 2.0), (-0.21, 0.21), (-2.0, 2.0))
"""The ranges the course cuts CartPole's four observations into bins over (chapter 12 shows why).

Cart position and pole angle: the limits at which an episode ends (2.4, and 12 degrees =
0.21 rad); Gymnasium's own bounds are twice that. The two velocities have no bounds; ±2
holds every cart speed and about 99 % of the angular speeds a random policy meets in 200
episodes. Values outside a range fall into its edge bins.
"""
KNOWN_RANGES = {"CartPole-v0": CARTPOLE_RANGES, "CartPole-v1": CARTPOLE_RANGES}
"""Env id -> ranges make_env(..., bins=...) uses for worlds whose observations are unbounded."""


class BinObservation(gym.ObservationWrapper):
    """A continuous (Box) observation turned into one whole number: the cell it falls in.

    ## Description
    Each dimension i of the observation has a range [low_i, high_i], cut into bins_i bins of
    equal width. A value below the range falls into the first bin and one above into the
    last, so every observation has a cell. The cell number combines the dimensions' bin
    indices like the digits of a number, the last dimension fastest (numpy's
    `ravel_multi_index`): with bins (3, 4), bin indices (2, 1) are cell 2 * 4 + 1 = 9.

    ## Observation Space
    `Discrete(prod(bins))`: a Q-table for it has one row per cell.

    ## Visits
    `visits[cell]` counts the observations that fell into each cell (resets included),
    from the wrapper's creation on: the state-visit histogram of everything it has seen.

    ## Arguments
    `BinObservation(env, bins, ranges=None)`: `bins` is one count for every dimension or one
    per dimension (1 ignores a dimension); `ranges` is a (low, high) pair per dimension,
    by default the observation space's own bounds, which must then be finite.

    Example:
        >>> import gymnasium as gym
        >>> from qlearn_helpers.binning import BinObservation
        >>> env = BinObservation(gym.make("MountainCar-v0"), bins=(6, 5))
        >>> env.observation_space
        Discrete(30)
        >>> env.cell([-1.2, 0.07])  # the lowest position bin, the highest speed bin
        4
    """

    def __init__(self, env: gym.Env, bins: int | Sequence[int],
                 ranges: Sequence[tuple[float, float]] | None = None):
        super().__init__(env)
        box = env.observation_space
        if not isinstance(box, spaces.Box) or len(box.shape) != 1:
            raise QLearnError(f"BinObservation cuts a one-dimensional Box observation into bins; "
                              f"this world observes {box}")
        self.bins = _bin_counts(bins, box.shape[0])
        self.ranges = _ranges(box, ranges)
        low, high = np.array(self.ranges).T
        self._low, self._scale = low, np.array(self.bins) / (high - low)
        self._last = np.array(self.bins) - 1
        self._strides = np.array([math.prod(self.bins[i + 1:]) for i in range(len(self.bins))], dtype=float)
        self.observation_space = spaces.Discrete(math.prod(self.bins))
        self.visits = np.zeros(math.prod(self.bins), dtype=np.int64)

    def bin_indices(self, observation: np.ndarray) -> np.ndarray:
        """Each dimension's bin index, values outside a range clipped into its edge bins.

        A NaN falls in no bin: it is refused (QLearnError) rather than turned into a wrong cell.
        """
        index = self._clipped(observation)
        if np.isnan(index).any():
            self._refuse(observation)
        return index.astype(np.int64)

    def cell(self, observation: np.ndarray) -> int:
        """The cell number of one observation (QLearnError for a NaN, as bin_indices)."""
        number = float(self._clipped(observation) @ self._strides)  # exact: cells < 2**53
        if number != number:  # a NaN went through: one scalar test, at every step
            self._refuse(observation)
        return int(number)

    def _clipped(self, observation):
        index = np.floor((np.asarray(observation, dtype=float) - self._low) * self._scale)
        return np.clip(index, 0, self._last)

    def _refuse(self, observation):
        raise QLearnError(f"observation {brief(observation)} holds NaN, which falls in no bin: "
                          "the world produced a value that is not a number")

    def observation(self, observation: np.ndarray) -> int:
        cell = self.cell(observation)
        self.visits[cell] += 1
        return cell

    def edges(self, dim: int) -> np.ndarray:
        """The bins_dim + 1 bin edges of dimension dim (the outer two are the range)."""
        lo, hi = self.ranges[dim]
        return np.linspace(lo, hi, self.bins[dim] + 1)


def _bin_counts(bins, n_dims: int) -> tuple[int, ...]:
    """bins as one whole count per dimension, each at least 1, their product at most MAX_CELLS."""
    many = isinstance(bins, (Sequence, np.ndarray)) and not isinstance(bins, (str, bytes))
    if many and len(bins) != n_dims:  # before reading it: a huge sequence is refused unread
        raise QLearnError(f"bins must be one number or {n_dims} of them, one per observation "
                          f"dimension; got {len(bins):,}: {brief(bins)}")
    counts = list(bins) if many else [bins] * n_dims
    counts = tuple(check_range(f"bins[{i}]", n, 1, MAX_CELLS, integer=True) for i, n in enumerate(counts))
    if math.prod(counts) > MAX_CELLS:
        raise QLearnError(f"bins {counts} make {math.prod(counts):,} cells; at most {MAX_CELLS:,} "
                          "fit a table")
    return counts


def _ranges(box: spaces.Box, ranges) -> tuple[tuple[float, float], ...]:
    """ranges as finite (low, high) pairs with low < high, one per dimension; box's bounds by default."""
    if ranges is None:
        ranges = list(zip(box.low.tolist(), box.high.tolist()))
        unbounded = [i for i, pair in enumerate(ranges) if not all(map(math.isfinite, pair))]
        if unbounded:
            raise QLearnError(f"observation dimension(s) {unbounded} of {box} have no finite bounds: "
                              "pass ranges=[(low, high), ...], one pair per dimension, chosen to "
                              "hold the values the agent meets")
    if len(ranges) != box.shape[0]:
        raise QLearnError(f"ranges must hold {box.shape[0]} (low, high) pairs, one per dimension; "
                          f"got {brief(ranges)}")
    pairs = []
    for i, pair in enumerate(ranges):
        low, high = (check_range(f"ranges[{i}][{j}]", v, -1e12, 1e12) for j, v in enumerate(pair))
        if not low < high:
            raise QLearnError(f"ranges[{i}] must have low < high, got ({low}, {high})")
        pairs.append((low, high))
    return tuple(pairs)


def bin_env(env: gym.Env, bins: int | Sequence[int]) -> BinObservation:
    """env with its Box observation cut into bins, over KNOWN_RANGES for its id or its own bounds."""
    env_id = env.spec.id if env.spec else None
    return BinObservation(env, bins, KNOWN_RANGES.get(env_id))
