"""The world's model: env.unwrapped.P as arrays, and where a grid world's states sit."""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from .errors import QLearnError, check_env


@dataclass
class Transitions:
    """The environment's model `env.unwrapped.P` as arrays of shape (states, actions, outcomes).

    Unused outcome slots have probability 0. `reward` is each outcome's mean reward;
    `reward_std` its standard deviation (0 except in worlds with noisy rewards, such
    as MaximizationBias-v0). `start` is the initial-state distribution, and state s
    offers the actions 0 ... `available_actions[s]` - 1 (all of them in the toy-text worlds).
    """

    prob: np.ndarray
    next_state: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray
    start: np.ndarray
    reward_std: np.ndarray
    available_actions: np.ndarray

    @property
    def n_states(self) -> int:
        return self.prob.shape[0]

    @property
    def n_actions(self) -> int:
        return self.prob.shape[1]


def transition_table(env: gym.Env) -> Transitions:
    """Read env.unwrapped.P into a Transitions table (CliffWalking, FrozenLake and Taxi have one)."""
    check_env(env)
    base = env.unwrapped
    P = getattr(base, "P", None)
    if P is None:
        name = env.spec.id if env.spec else type(base).__name__
        raise QLearnError(f"{name} has no transition table P (env.unwrapped.P): this needs a world "
                          "with a model, such as CliffWalking, FrozenLake or Taxi; a binned world "
                          "is learned from its steps only (train)")
    n_s, n_a = env.observation_space.n, env.action_space.n
    k = max(len(P[s][a]) for s in range(n_s) for a in range(n_a))
    shape = (n_s, n_a, k)
    std = np.asarray(getattr(base, "reward_std", np.zeros((n_s, n_a))), float)
    transitions = Transitions(
        np.zeros(shape), np.zeros(shape, dtype=np.int64), np.zeros(shape), np.zeros(shape, dtype=bool),
        np.asarray(base.initial_state_distrib, float), np.repeat(std[:, :, None], k, axis=2),
        np.asarray(getattr(base, "available_actions", np.full(n_s, n_a)), dtype=np.int64))
    for s in range(n_s):
        for a in range(n_a):
            for i, (p, s2, r, done) in enumerate(P[s][a]):
                transitions.prob[s, a, i] = p
                transitions.next_state[s, a, i] = s2
                transitions.reward[s, a, i] = r
                transitions.terminated[s, a, i] = done
    return transitions


def grid_shape(env: gym.Env) -> tuple[int, int] | None:
    """(rows, cols) of a grid world, or None when states are not grid cells (Taxi)."""
    base = env.unwrapped
    shape = getattr(base, "shape", None)  # CliffWalking
    if shape is None and hasattr(base, "desc"):  # FrozenLake; Taxi's desc is a drawing, not cells
        shape = base.desc.shape
    if shape is None or int(np.prod(shape)) != env.observation_space.n:
        return None
    return tuple(int(n) for n in shape)
