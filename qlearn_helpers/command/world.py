"""The command's world: --env-option values typed from text, the world made from them, and a guard
that turns the world's own error during training into an early stop that keeps every finished episode."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import gymnasium as gym

from ..errors import QLearnError, brief
from ..worlds import make_env

if TYPE_CHECKING:
    from ..config import Config

Value = bool | int | float | str | None | tuple


def _scalar(text: str) -> bool | int | float | str | None:
    word = text.strip().lower()
    if word in ("true", "false"):
        return word == "true"
    if word == "none":
        return None
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def option_value(text: str) -> Value:
    """A typed value from the command line: true/false, none, an integer, a number, the text, or a
    tuple of these: 1,0,0 or (1,0,0) or [1,0,0] (a trailing comma makes one: 6,)."""
    stripped = text.strip()
    bracketed = len(stripped) >= 2 and stripped[0] + stripped[-1] in ("()", "[]")
    if not bracketed and "," not in stripped:
        return _scalar(text)
    inner = stripped[1:-1] if bracketed else stripped
    parts = inner.split(",")
    if parts and not parts[-1].strip():  # "6," and "()" : a trailing comma, an empty tuple
        parts = parts[:-1]
    if any(not part.strip() for part in parts):
        raise QLearnError(f"env option value {text!r} has an empty item; write items between commas, "
                          "such as 1,0,0")
    return tuple(_scalar(part.strip()) for part in parts)


def env_options(items: Iterable[str]) -> dict[str, Value]:
    """--env-option KEY=VALUE items as a dict of typed values, e.g. {'is_slippery': False}."""
    options: dict[str, Value] = {}
    for item in items:
        key, equals, text = item.partition("=")
        key = key.strip()
        if not equals or not key.isidentifier():
            raise QLearnError(f"env option must look like KEY=VALUE, e.g. is_slippery=false; "
                              f"got {brief(item)}")
        if key == "render_mode":
            raise QLearnError("env option render_mode is chosen by the command itself")
        value = option_value(text)
        if key in options:
            raise QLearnError(f"env option {key} is given twice ({brief(options[key])} and {brief(value)}); "
                              "give it once")
        options[key] = value
    return options


def open_env(env_id: str, options: Mapping[str, object], render_mode: str | None = None) -> gym.Env:
    """make_env with the environment's options; anything its constructor raises is a QLearnError."""
    try:
        return make_env(env_id, render_mode=render_mode, **options)
    except QLearnError:
        raise
    except Exception as err:  # the world's own constructor refused: one line, before training
        about = f" ({brief(dict(options))})" if options else ""
        raise QLearnError(f"{env_id}{about} cannot be made: {type(err).__name__}: {one_line(err)}") from None


def one_line(err: BaseException, limit: int = 300) -> str:
    """An error's message on one line, cut to limit characters."""
    text = " ".join(str(err).split()) or type(err).__name__
    return text if len(text) <= limit else text[:limit - 3] + "..."


class WorldFailed(KeyboardInterrupt):
    """The world raised during training: train() stops on it as on Ctrl-C, keeping every finished episode."""


class GuardedWorld(gym.Wrapper):
    """env, with the first error its reset() or step() raises kept in `error` and turned into WorldFailed.

    train() keeps every finished episode when it is stopped (a KeyboardInterrupt); a world that
    raises stops it the same way, so the run keeps its finished episodes instead of losing them.
    `episode` counts the resets: the episode (from 1) that was under way when the error came.
    """

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.episode, self.error = 0, None

    def reset(self, **kwargs: Any) -> tuple[Any, dict]:
        self.episode += 1
        return self._guarded(self.env.reset, **kwargs)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict]:
        return self._guarded(self.env.step, action)

    def _guarded(self, call, *args, **kwargs):
        try:
            return call(*args, **kwargs)
        except Exception as err:
            self.error = err
            raise WorldFailed(type(err).__name__) from err

    def failure(self) -> dict[str, object] | None:
        """What summary.json says of the error: its episode and the error; None if there was none."""
        if self.error is None:
            return None
        return {"step": "training", "episode": self.episode,
                "error": f"{type(self.error).__name__}: {one_line(self.error)}"}


def seeded_map_note(config: Config, before: Mapping[str, object], after: Mapping[str, object]) -> str | None:
    """A note saying the random map was drawn from the seed, when it was."""
    if "desc" in after and "desc" not in before:
        return (f"note: {config.env_id}'s random map is drawn from --seed {config.seed} "
                f"(desc={','.join(after['desc'])}, kept in config.json)")
    return None
