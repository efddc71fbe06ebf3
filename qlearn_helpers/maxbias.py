"""Sutton & Barto's Example 6.7 as a Gymnasium world, registered as MaximizationBias-v0 on import."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .errors import check_range

A, B, END = 0, 1, 2
LEFT, RIGHT = 0, 1


class MaximizationBiasEnv(gym.Env):
    """Two states where a max over noisy estimates makes a bad move look good.

    ## Description
    From Sutton & Barto, *Reinforcement Learning: An Introduction* (2nd ed., 2018),
    Example 6.7 and Figure 6.5. The episode starts in A. Right ends it at once;
    left leads to B, where every one of B's actions ends it with a reward drawn
    from a normal distribution of mean -0.1. Going left is worse on average
    (-0.1 against 0), yet Q-learning's estimate of it, max over B's noisy
    estimates, starts above 0: it goes left far more often than exploration alone
    would make it.

    ## Action Space
    `Discrete(n_actions_b)` (10 by default). In A, 0 is left and 1 is right; in
    B, all of them end the episode with the same kind of reward.

    ## Actions offered
    A offers only left and right: `available_actions` is [2, n_actions_b, n_actions_b].
    `train_many` (Figure 6.5's runs) explores and chooses among a state's first
    `available_actions[s]` actions, as the book's agent does. The other actions of A do
    what right does, so `train()`, which explores every action of the action space, and a
    greedy policy read from a whole row still behave well. No transition leads into A, so
    the update rules, which read the next state's whole row, never see those cells.

    ## Observation Space
    `Discrete(3)`: 0 is A, 1 is B, 2 the end (entered when the episode ends).

    ## Starting State
    Always A.

    ## Rewards
    0 for A's moves. Each of B's actions: mean + std * N(0, 1), mean -0.1 and
    std 1 by default (the book's variance 1).

    ## Episode End
    Terminated after right in A (1 step) or after B's action (2 steps): an
    episode's length tells which way it went.

    ## Transition table
    `P[s][a]` lists (probability, next state, reward, terminated) as in the
    toy-text worlds. A continuous reward has no finite list of outcomes, so P
    holds its **mean**, which is all value iteration needs (it works with
    expected rewards), and `reward_std[s, a]` holds its standard deviation.
    `transition_table` reads both, and `train_many` draws mean + std * N(0, 1) at
    every step, as `step` does.

    ## Arguments
    `make_env("MaximizationBias-v0", n_actions_b=10, mean=-0.1, std=1.0)`.

    ## Rendering
    `render_mode="ansi"`: one line such as `A [B] end`.

    ## Version History
    - v0: first version.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 1}

    def __init__(self, n_actions_b: int = 10, mean: float = -0.1, std: float = 1.0,
                 render_mode: str | None = None):
        n_actions_b = check_range("n_actions_b", n_actions_b, 2, 1000, integer=True)
        self.mean = check_range("mean", mean, -1e6, 1e6)
        self.std = check_range("std", std, 0, 1e6)
        self.render_mode = render_mode
        self.observation_space = spaces.Discrete(3)
        self.action_space = spaces.Discrete(n_actions_b)
        self.available_actions = np.array([2, n_actions_b, n_actions_b])
        self.initial_state_distrib = np.array([1.0, 0.0, 0.0])
        self.reward_std = np.zeros((3, n_actions_b))
        self.reward_std[B] = self.std
        right = [(1.0, END, 0.0, True)]
        self.P = {
            A: {a: [(1.0, B, 0.0, False)] if a == LEFT else right for a in range(n_actions_b)},
            B: {a: [(1.0, END, self.mean, True)] for a in range(n_actions_b)},
            END: {a: [(1.0, END, 0.0, True)] for a in range(n_actions_b)},
        }
        self.s = A

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[int, dict]:
        super().reset(seed=seed)
        self.s = A
        return A, {"prob": 1.0}

    def step(self, action: int) -> tuple[int, float, bool, bool, dict]:
        _, s2, reward, terminated = self.P[self.s][int(action)][0]
        if self.reward_std[self.s, action] > 0:
            reward += self.reward_std[self.s, action] * float(self.np_random.standard_normal())
        self.s = s2
        return s2, reward, terminated, False, {"prob": 1.0}

    def render(self) -> str | None:
        if self.render_mode == "ansi":
            return " ".join(f"[{name}]" if s == self.s else name
                            for s, name in enumerate(("A", "B", "end")))
        return None


if "MaximizationBias-v0" not in gym.registry:
    gym.register("MaximizationBias-v0", entry_point="qlearn_helpers.maxbias:MaximizationBiasEnv")
