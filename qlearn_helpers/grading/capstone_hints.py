"""What held a capstone run back: hints from its own settings, training curve and table.

Each hint names a number of the run it describes (the run that fell short, never another),
and what to change. The checker computes them in its fresh process, from that run's series.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import Config
from ..course.oracle import timeout_share
from ..transitions import Transitions
from .capstone_worlds import percent


@dataclass(frozen=True)
class Run:
    """One training run as the hints read it: its series, its greedy table and its share."""

    returns: np.ndarray
    lengths: np.ndarray
    epsilons: np.ndarray
    Qtable: np.ndarray
    share: float


def _reached(goal: str, n: int) -> str:
    if n == 0:
        return f"never reached {goal}"
    return f"reached {goal} " + ("once" if n == 1 else f"only {n} times")


def setting_hints(world, config: Config, run: Run, aimed_share: float, pass_share: float) -> list[str]:
    """Hints about the settings themselves: the discount, the step cap, optimism, epsilon's schedule."""
    hints = []
    returns, lengths, eps = run.returns, run.lengths, run.epsilons
    n = len(returns)
    reached = world.reached(returns, lengths, config.max_steps)
    capped = float(np.mean(lengths >= config.max_steps)) if n else 0.0
    if aimed_share < pass_share:
        hints.append(f"with discount_factor={config.discount_factor} the agent aims for a policy that "
                     f"reaches {percent(aimed_share)} here (the exact optimal table for that discount). "
                     "A discount below 1 makes a later success worth less, so it prefers quick, risky "
                     "routes: try one closer to 1")
    if config.max_steps < world.max_steps:
        hints.append(f"you trained with max_steps={config.max_steps} while the world allows "
                     f"{world.max_steps}: {100 * capped:.0f} % of your training episodes were cut short")
    if config.initial_value > 0 and config.discount_factor == 1 and capped > 0.5:
        hints.append(f"with an optimistic start ({config.initial_value}) and discount 1, a move that "
                     "keeps you in place keeps its optimistic value for ever (target 0 + 1 * max Q(s')): "
                     f"{100 * capped:.0f} % of your training episodes ran to the step cap. A discount "
                     "just below 1 lets such values fall")
    low = np.flatnonzero(eps < 0.1)
    if n and config.initial_value <= 0 and low.size and eps[0] >= 0.1 and reached[:low[0]].sum() < 10:
        k = int(low[0])
        hints.append(f"epsilon decayed too fast: it was below 0.1 by episode {k:,}, and by then the "
                     f"agent had {_reached(world.goal, int(reached[:k].sum()))}; after that it mostly "
                     "repeats its greedy choice. Decay more slowly (a smaller decay_rate) or start "
                     "optimistic (initial_value above the true values)")
    elif n and reached.sum() < max(10, 0.01 * n):
        hints.append(f"too few successes to learn from: the agent reached {world.goal} in "
                     f"{int(reached.sum())} of {n:,} training episodes")
    return hints


def trend(returns: np.ndarray) -> tuple[float, float, float]:
    """A least-squares line through returns: its value at the first and last episode, and the
    standard error of that rise (a 0/1 curve such as the lake's is noisy: a line over many
    episodes tells a rise from luck where two short windows cannot)."""
    x = np.arange(len(returns), dtype=float)
    slope, intercept = np.polyfit(x, returns, 1)
    residuals = returns - (intercept + slope * x)
    spread = np.sqrt((residuals @ residuals) / (len(x) - 2) / ((x - x.mean()) @ (x - x.mean())))
    span = len(returns) - 1
    return intercept, intercept + slope * span, spread * span


def learning_hints(world, config: Config, run: Run, transitions: Transitions, env, Q_aimed: np.ndarray,
                   aimed_share: float) -> list[str]:
    """Hints about what training left unlearned: time-outs, a rising curve, a step size too large."""
    hints = []
    returns, eps = run.returns, run.epsilons
    n = len(returns)
    timeouts = timeout_share(env, run.Qtable, world.max_steps)
    aimed_timeouts = timeout_share(env, Q_aimed, world.max_steps)
    if timeouts > aimed_timeouts + 0.01:
        hints.append(f"its greedy policy runs out the clock in {percent(timeouts)} of episodes, the exact "
                     f"optimal table for your discount in {percent(aimed_timeouts)}: somewhere it goes "
                     "round in circles or pushes against a wall, usually in states it saw too rarely to "
                     "learn them. Train longer, or explore more")
    if n >= 20:
        start, end, error = trend(returns[n // 2:])
        calm = float(np.ptp(eps[n // 2:])) < 0.05  # else less exploring could explain the rise
        if calm and error > 0 and end - start > 3 * error:
            hints.append(f"too few episodes: its training reward was still rising at the end (a "
                         f"straight line through the second half of training climbs from {start:.3f} "
                         f"to {end:.3f} per episode, with epsilon nearly unchanged): train longer")
        elif eps[-1] > 0.1 and config.decay_rate > 0:
            hints.append(f"training stopped while epsilon was still {eps[-1]:.2f}: your decay was made "
                         "for a longer run. Train longer, or decay faster")
    slippery = bool(((transitions.prob > 0) & (transitions.prob < 1)).any())
    successes = world.reached(returns, run.lengths, config.max_steps).sum()
    if slippery and config.learning_rate >= 0.3 and successes >= 10 and run.share < aimed_share - 0.02:
        hints.append(f"learning_rate={config.learning_rate} is high for a world where moves slip: each "
                     f"update moves a value {100 * config.learning_rate:.0f} % of the way to the outcome "
                     f"of one random slip, so values jump instead of settling. This table reaches "
                     f"{percent(run.share)}, the exact optimal table for your discount "
                     f"{percent(aimed_share)}; a step of 0.1 or less averages over many slips")
    return hints
