"""Pictures of the greedy path: its frames, and an animated GIF of them (the article's video)."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

import gymnasium as gym
import imageio.v3 as iio
import numpy as np

from .config import MAX_STEPS
from .errors import QLearnError, check_q_table, check_range
from .tabular import greedy_action

MAX_FRAMES = 500
"""Most frames of a recording (each is held in memory until the GIF is written): 2 minutes at 4 fps."""


@dataclass
class GreedyFrames:
    """The frames of one greedy episode, and why the recording stopped before the episode's end, if it did."""

    frames: list[np.ndarray]
    note: str = ""


def greedy_frames(env: gym.Env, Qtable: np.ndarray, max_steps: int, seed: int | None = None,
                  max_frames: int = MAX_FRAMES) -> GreedyFrames:
    """Play one greedy episode and keep env.render() after the reset and after every step.

    The recording stops when the episode ends, after max_steps steps, after max_frames frames,
    or when the path comes back to a state by moves that are certain: from there it would go
    round the same loop for ever. The note says which, when it is not the episode's end.
    """
    if getattr(env, "render_mode", None) != "rgb_array":
        raise QLearnError(f"recording needs an env made with render_mode='rgb_array', got "
                          f"render_mode={getattr(env, 'render_mode', None)!r}")
    max_steps = check_range("max_steps", max_steps, 1, MAX_STEPS, integer=True)
    max_frames = check_range("max_frames", max_frames, 1, 100_000, integer=True)
    check_q_table(Qtable, env)
    state, _ = env.reset(seed=seed)
    recording = GreedyFrames([env.render()])
    seen, all_certain = {state}, True
    for step in range(1, max_steps + 1):
        if step >= max_frames:
            recording.note = f"stopped at max_frames={max_frames} before the episode ended"
            return recording
        action = greedy_action(Qtable, state)
        all_certain = all_certain and _certain(env, state, action)
        state, _, terminated, truncated, _ = env.step(action)
        recording.frames.append(env.render())
        if terminated or truncated:
            return recording
        if state in seen and all_certain:
            recording.note = (f"stopped after {step} steps: the greedy path came back to state {state} "
                              "and would go round that loop for ever")
            return recording
        seen.add(state)
    recording.note = f"stopped at max_steps={max_steps} before the episode ended"
    return recording


def _certain(env, state, action):
    """True if the world's model says this move has one outcome, with a fixed reward."""
    P, noisy = getattr(env.unwrapped, "P", None), getattr(env.unwrapped, "reward_std", None)
    if P is None or (noisy is not None and noisy[state, action]):
        return False
    outcomes = P[state][action]
    return len(outcomes) == 1 and outcomes[0][0] == 1.0


def record_frames(env: gym.Env, Qtable: np.ndarray, max_steps: int, seed: int | None = None) -> np.ndarray:
    """RGB frames of one greedy episode, start position included: an array (frames, H, W, 3)."""
    return np.stack(greedy_frames(env, Qtable, max_steps, seed).frames)


def save_gif(frames: Sequence[np.ndarray] | Iterator[np.ndarray], path: str | Path | BinaryIO,
             fps: float = 4) -> str | Path | BinaryIO:
    """Write frames as an animated GIF that loops forever (imageio); returns path (a file name or object)."""
    fps = check_range("fps", fps, 0, 100, low_open=True)
    frames = [np.asarray(frame, dtype=np.uint8) for frame in frames]
    if not frames:
        raise QLearnError("a GIF needs at least one frame")
    iio.imwrite(path, np.stack(frames), extension=".gif", duration=round(1000 / fps), loop=0)
    return path
