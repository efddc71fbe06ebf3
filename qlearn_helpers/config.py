"""Hyperparameters of a training run, validated the moment they are set."""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, field


class QLearnError(ValueError):
    """A parameter outside its allowed range; the message names both."""


def check_range(name, value, low, high, *, low_open=False, integer=False):
    """Raise QLearnError unless low <(=) value <= high; return the value."""
    kind = "an integer" if integer else "a number"
    bad_type = isinstance(value, bool) or not isinstance(value, numbers.Real) or (
        integer and not float(value).is_integer()
    )
    if bad_type or math.isnan(value):
        raise QLearnError(f"{name} must be {kind}, got {value!r}")
    too_low = value <= low if low_open else value < low
    if too_low or value > high:
        if high == math.inf:
            allowed = f"{kind} {'>' if low_open else '>='} {low}"
        else:
            allowed = f"in {'(' if low_open else '['}{low}, {high}]"
        raise QLearnError(f"{name} must be {allowed}, got {value!r}")
    return int(value) if integer else float(value)


@dataclass
class Config:
    """The article's hyperparameters (its `configs` Namespace) plus a seed.

    The defaults are the article's own values; `Config.quick()` is the shorter
    run the command line uses by default.
    """

    n_training_episodes: int = 100_000
    """Episodes to train for. The greedy policy already scores -13 after a few hundred."""
    learning_rate: float = 0.7
    """Step size alpha of the update, in (0, 1]."""
    n_eval_episodes: int = 100
    """Greedy episodes that `evaluate_agent` averages over."""
    env_id: str = "CliffWalking-v1"
    """Gymnasium id of a toy-text environment (the article's v0 is now v1)."""
    max_steps: int = 99
    """Step cap per episode; CliffWalking has no time limit of its own."""
    discount_factor: float = 0.95
    """Discount gamma in [0, 1]: how much a reward one step later is worth."""
    eval_seed: list[int] = field(default_factory=list)
    """Per-episode reset seeds for evaluation; empty means unseeded resets."""
    max_epsilon: float = 1.0
    """Exploration probability at episode 0."""
    min_epsilon: float = 0.05
    """Exploration probability that the decay approaches."""
    decay_rate: float = 0.0005
    """Exponential decay rate of epsilon per episode, >= 0 (0 keeps it fixed)."""
    seed: int = 42
    """Seeds the environment and the agent's random generator."""

    def __post_init__(self):
        self.n_training_episodes = check_range(
            "n_training_episodes", self.n_training_episodes, 1, math.inf, integer=True)
        self.learning_rate = check_range("learning_rate", self.learning_rate, 0, 1, low_open=True)
        self.n_eval_episodes = check_range(
            "n_eval_episodes", self.n_eval_episodes, 1, math.inf, integer=True)
        if not isinstance(self.env_id, str) or not self.env_id:
            raise QLearnError(f"env_id must be a Gymnasium id such as 'CliffWalking-v1', got {self.env_id!r}")
        self.max_steps = check_range("max_steps", self.max_steps, 1, math.inf, integer=True)
        self.discount_factor = check_range("discount_factor", self.discount_factor, 0, 1)
        self.max_epsilon = check_range("max_epsilon", self.max_epsilon, 0, 1)
        self.min_epsilon = check_range("min_epsilon", self.min_epsilon, 0, 1)
        if self.min_epsilon > self.max_epsilon:
            raise QLearnError(
                f"min_epsilon must be <= max_epsilon, got {self.min_epsilon} > {self.max_epsilon}")
        self.decay_rate = check_range("decay_rate", self.decay_rate, 0, math.inf)
        self.seed = check_range("seed", self.seed, 0, 2**32 - 1, integer=True)
        self.eval_seed = [check_range("eval_seed[]", s, 0, 2**32 - 1, integer=True)
                          for s in self.eval_seed]
        if self.eval_seed and len(self.eval_seed) < self.n_eval_episodes:
            raise QLearnError(
                f"eval_seed must be empty or hold at least n_eval_episodes={self.n_eval_episodes} "
                f"seeds, got {len(self.eval_seed)}")

    @classmethod
    def quick(cls, **overrides):
        """The article's values with 2,000 episodes: seconds instead of minutes."""
        return cls(**{"n_training_episodes": 2_000, **overrides})

    def replace(self, **changes):
        """A validated copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def to_dict(self):
        """Plain dict, ready for JSON and W&B."""
        return dataclasses.asdict(self)


def _field_docs():
    """Read each field's docstring from this file, so --help and the code agree."""
    import ast
    import inspect

    tree = ast.parse(inspect.getsource(Config))
    body = tree.body[0].body
    docs = {}
    for node, after in zip(body, body[1:]):
        if isinstance(node, ast.AnnAssign) and isinstance(after, ast.Expr):
            docs[node.target.id] = after.value.value
    return docs


FIELD_DOCS = _field_docs()
