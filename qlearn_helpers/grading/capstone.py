"""The capstone (chapter 11): your algorithm and hyperparameters on two harder worlds, graded exactly.

A grade compares the exact expected return G of your greedy policy (`greedy_return`, no
sampling) with the best return any policy can expect within the world's step cap, B, and
with a floor F, the return of an episode that achieves nothing and runs out the clock:

    share = (G - F) / (B - F)

F is 0 on FrozenLake8x8 (never reaching the goal) and -200 on Taxi (200 steps at -1
without a delivery). On Taxi a plain G / B would be meaningless around 0, and a random
policy (-771 on Taxi, mostly for illegal pick-ups and drop-offs) as the zero would grade a
policy that times out on one start in ten at 97 %. With F, a share of 95 % on Taxi allows
about 10 reward points lost per episode: one start in twenty timing out.

B is computed by dynamic programming over the steps left: the best any policy can do in
200 steps, even one that looks at the clock. A Q-table's greedy policy cannot, so on
FrozenLake8x8 even the best table reaches about 98 % of B; the report shows what a
perfectly learned table with your discount would reach.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np
from scipy import stats

from ..algorithms import check_algorithm
from ..config import Config
from ..course.many_runs import train_many
from ..course.oracle import best_return, greedy_return, timeout_share, value_iteration
from ..errors import QLearnError, check_range
from ..evaluation import evaluate_agent
from ..training import TrainingResult, train
from ..transitions import transition_table
from ..worlds import find_env_id, make_env
from .judging import ExerciseError

PASS_SHARE = 0.95
"""A share of the best possible at or above this passes."""
EVAL_EPISODES = 1_000
"""Greedy episodes of the sampled estimate, each reset with its own fixed seed."""
SEED_BLOCK = 1_000_000
"""check_capstone(seed=s) evaluates on reset seeds s * SEED_BLOCK, s * SEED_BLOCK + 1, ..."""
RETRAIN_RUNS = 2
"""check_capstone(seed=s), s > 0, also retrains your choices this many times, seeded by s; the
median of your table's share and theirs must reach the pass mark too."""


@dataclass(frozen=True)
class CapstoneWorld:
    """A capstone world: its id, the step cap it is graded within, and its floor."""

    name: str
    env_id: str
    max_steps: int
    """The world's own step cap (its TimeLimit): grades count at most this many steps."""
    floor: float
    """The return of an episode that achieves nothing and runs out the clock: a share of 0."""
    floor_means: str
    reached: Callable[[np.ndarray, np.ndarray, int], np.ndarray] = field(repr=False)
    """reached(returns, lengths, max_steps): which training episodes reached the goal."""
    goal: str = "the goal"


CAPSTONE_WORLDS = {w.name: w for w in [
    CapstoneWorld("FrozenLake8x8", "FrozenLake8x8-v1", 200, 0.0, "never reaching the goal",
                  lambda returns, lengths, cap: returns > 0),
    # A Taxi episode ends before the cap only by a delivery.
    CapstoneWorld("Taxi", find_env_id("Taxi"), 200, -200.0,
                  "200 steps at -1 without a delivery or a wrong pick-up or drop-off",
                  lambda returns, lengths, cap: lengths < cap, goal="a delivery"),
]}
"""Name -> CapstoneWorld. FrozenLake8x8 is slippery (its default), as chapter 11 asks."""


def capstone_world(config: Config) -> CapstoneWorld:
    """The capstone world config trains on; QLearnError for any other env_id."""
    for world in CAPSTONE_WORLDS.values():
        if config.env_id == world.env_id:
            return world
    ids = ", ".join(w.env_id for w in CAPSTONE_WORLDS.values())
    raise QLearnError(f"config.env_id must be one of the capstone's worlds, {ids}; got {config.env_id!r}")


def percent(share: float) -> str:
    """A share in per cent, rounded down: 99.96 % shows as 99.9 %, so 100.0 % means the best itself."""
    return f"{math.floor(round(1000 * share, 6)) / 10:.1f} %"


def share_of_best(value: float, world: CapstoneWorld, best: float) -> float:
    """(value - floor) / (best - floor): 0 for running out the clock, 1 for the best possible."""
    return (value - world.floor) / (best - world.floor)


@dataclass(frozen=True, repr=False)
class CapstoneGrade:
    """One world's grade: exact returns, the sampled estimate beside them, and what held you back."""

    world: str
    algorithm: str
    config: Config
    share: float
    """(greedy_return - floor) / (best - floor) of your table."""
    greedy_return: float
    """Exact expected return of your greedy policy within the step cap."""
    best: float
    """The most any policy can expect within the step cap."""
    floor: float
    perfect_table: float
    """greedy_return of the exact optimal table for your discount factor: your discount's ceiling."""
    estimate: float
    """Mean return of EVAL_EPISODES greedy episodes on the fixed evaluation seeds."""
    ci95: tuple[float, float]
    eval_seeds: tuple[int, int]
    """First and last reset seed of the evaluation."""
    hints: tuple[str, ...]
    retrained: tuple[float, ...] = ()
    """Shares of the tables retrained from your choices with other seeds (the hidden tests)."""
    result: TrainingResult | None = None
    """What training returned: the graded table and the training curves."""
    seconds: float | None = None
    """How long check_capstone's training took, if it trained."""

    @property
    def passed(self) -> bool:
        """Your table reaches the pass mark, and so do most of (it, the retrained tables): the median."""
        return self.share >= PASS_SHARE and float(np.median((self.share, *self.retrained))) >= PASS_SHARE

    def __repr__(self):
        return (f"CapstoneGrade({self.world}: {percent(self.share)} of the best possible, "
                f"{'passed' if self.passed else 'not passed'})")

    def report(self) -> str:
        """The grade as the checker prints it."""
        world, c = CAPSTONE_WORLDS[self.world], self.config
        mark = "✓" if self.passed else "✗"
        lines = [
            f"{self.world} ({c.env_id}), {self.algorithm}, {c.n_training_episodes:,} episodes:",
            f"  {mark} your policy reaches {percent(self.share)} of the best possible "
            f"(pass mark {100 * PASS_SHARE:.0f} %)",
            f"    exact expected return of your greedy policy {self.greedy_return:.4f}; best possible "
            f"within {world.max_steps} steps {self.best:.4f}; floor {world.floor:g} ({world.floor_means})",
            f"    a perfectly learned table with your discount {c.discount_factor} would reach "
            f"{self.perfect_table:.4f} ({percent(share_of_best(self.perfect_table, world, self.best))})",
            f"    sampled: {self.estimate:.4f} over {EVAL_EPISODES:,} greedy episodes on seeds "
            f"{self.eval_seeds[0]}-{self.eval_seeds[1]}, 95 % CI [{self.ci95[0]:.4f}, {self.ci95[1]:.4f}]",
        ]
        if self.retrained:
            median = float(np.median((self.share, *self.retrained)))
            lines.append(f"    your choices retrained with {len(self.retrained)} other seeds reach "
                         + " and ".join(percent(s) for s in self.retrained)
                         + f"; the median with yours is {percent(median)}")
        if self.hints:
            lines.append("  what held you back:" if not self.passed else "  what would get you closer:")
            lines += [f"    - {hint}" for hint in self.hints]
        elif not self.passed:
            lines.append("  nothing in your settings stands out: compare your training curve with "
                         "the lesson's, and try more episodes")
        return "\n".join(lines)


def _reached(goal: str, n: int) -> str:
    if n == 0:
        return f"never reached {goal}"
    return f"reached {goal} " + ("once" if n == 1 else f"only {n} times")


def _setting_hints(world, config, result, perfect_share) -> list[str]:
    """Hints about the settings themselves: discount, step cap, optimism, the epsilon schedule."""
    hints = []
    returns, lengths, eps = result.episode_returns, result.episode_lengths, result.epsilons
    n = len(returns)
    reached = world.reached(returns, lengths, config.max_steps)
    capped = float(np.mean(lengths >= config.max_steps)) if n else 0.0
    if perfect_share < PASS_SHARE:
        hints.append(f"your discount caps you: even the exact optimal table for discount_factor="
                     f"{config.discount_factor} reaches only {percent(perfect_share)} here. A discount "
                     "below 1 makes a later success worth less, so its policy takes faster, riskier "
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


def _trend(returns: np.ndarray) -> tuple[float, float, float]:
    """A least-squares line through returns: its value at the first and last episode, and the
    standard error of that rise (a 0/1 curve such as the lake's is noisy: a line over many
    episodes tells a rise from luck where two short windows cannot)."""
    fit = stats.linregress(np.arange(len(returns)), returns)
    span = len(returns) - 1
    return fit.intercept, fit.intercept + fit.slope * span, fit.stderr * span


def _learning_hints(world, config, result, env, Qtable, Q_exact, share, perfect_share) -> list[str]:
    """Hints about what training left unlearned: time-outs, a rising curve, a step size too large."""
    hints = []
    returns, eps = result.episode_returns, result.epsilons
    n = len(returns)
    timeouts = timeout_share(env, Qtable, world.max_steps)
    perfect_timeouts = timeout_share(env, Q_exact, world.max_steps)
    if timeouts > perfect_timeouts + 0.01:
        hints.append(f"your greedy policy runs out the clock in {percent(timeouts)} of episodes, a "
                     f"perfect table with your discount in {percent(perfect_timeouts)}: somewhere it goes "
                     "round in circles or pushes against a wall, usually in states it saw too rarely to "
                     "learn them. Train longer, or explore more")
    if n >= 20:
        start, end, error = _trend(returns[n // 2:])
        calm = float(np.ptp(eps[n // 2:])) < 0.05  # else less exploring could explain the rise
        if calm and error > 0 and end - start > 3 * error:
            hints.append(f"too few episodes: your training reward was still rising at the end (a "
                         f"straight line through the second half of training climbs from {start:.3f} "
                         f"to {end:.3f} per episode, with epsilon nearly unchanged): train longer")
        elif eps[-1] > 0.1 and config.decay_rate > 0:
            hints.append(f"training stopped while epsilon was still {eps[-1]:.2f}: your decay was made "
                         "for a longer run. Train longer, or decay faster")
    prob = transition_table(env).prob
    slippery = bool(((prob > 0) & (prob < 1)).any())
    successes = world.reached(returns, result.episode_lengths, config.max_steps).sum()
    if slippery and config.learning_rate >= 0.3 and successes >= 10 and share < perfect_share - 0.02:
        hints.append(f"learning_rate={config.learning_rate} is high for a slippery world: each update "
                     f"moves a value {100 * config.learning_rate:.0f} % of the way to the outcome of one "
                     f"random slip, so values jump instead of settling. Your table reaches {percent(share)} "
                     f"where a perfect one with your discount reaches {percent(perfect_share)}; a step of "
                     "0.1 or less averages over many slips")
    return hints


def grade_capstone(result: TrainingResult, config: Config, *, seed: int = 0) -> CapstoneGrade:
    """Grade a table trained by train(env, config, algorithm=...) on a capstone world (no printing).

    Args:
        result: what train() returned; its Qtable is graded.
        config: the Config it was trained with (its env_id says which world).
        seed: 0 for the evaluation seeds everyone uses; another number draws another set.

    Returns:
        A CapstoneGrade: share of the best possible, exact returns, sampled estimate, hints.
    """
    seed = check_range("seed", seed, 0, 4_000, integer=True)
    if not isinstance(config, Config):
        raise QLearnError(f"config must be the Config you trained with, got {type(config).__name__}")
    world = capstone_world(config)
    if not isinstance(result, TrainingResult):
        raise QLearnError("result must be what train(env, config, algorithm=...) returned, got "
                          f"{type(result).__name__}")
    if not result.interrupted and len(result.episode_returns) != config.n_training_episodes:
        raise QLearnError(f"pass the Config you trained with: it says n_training_episodes="
                          f"{config.n_training_episodes:,}, the result has "
                          f"{len(result.episode_returns):,} episodes")
    env = make_env(world.env_id)
    best = best_return(env, world.max_steps)
    value = greedy_return(env, result.Qtable, world.max_steps)
    Q_exact, _ = value_iteration(env, config.discount_factor)
    perfect = greedy_return(env, Q_exact, world.max_steps)
    share, perfect_share = share_of_best(value, world, best), share_of_best(perfect, world, best)
    seeds = list(range(seed * SEED_BLOCK, seed * SEED_BLOCK + EVAL_EPISODES))
    mean, std = evaluate_agent(env, world.max_steps, EVAL_EPISODES, result.Qtable, seeds)
    half = 1.96 * std / math.sqrt(EVAL_EPISODES)
    hints = _setting_hints(world, config, result, perfect_share)
    if share < PASS_SHARE:
        hints += _learning_hints(world, config, result, env, result.Qtable, Q_exact, share, perfect_share)
    env.close()
    return CapstoneGrade(world.name, result.algorithm, config, share, value, best, world.floor, perfect,
                         mean, (mean - half, mean + half), (seeds[0], seeds[-1]), tuple(hints),
                         result=result)


def _choices(choose: Callable[[], tuple[str, Config]]) -> tuple[str, Config]:
    """(algorithm, config) from the learner's function, or an ExerciseError that says what to fix."""
    name = getattr(choose, "__name__", "your function")
    try:
        chosen = choose()
    except NotImplementedError:
        raise ExerciseError(f"{name} is not written yet: replace `raise NotImplementedError` with your "
                            "choices, run its cell, then run this check again.") from None
    except Exception as err:  # the learner's bug, in one line
        raise ExerciseError(f"calling {name} raised {type(err).__name__}: {err}") from None
    if not (isinstance(chosen, tuple) and len(chosen) == 2 and isinstance(chosen[1], Config)):
        raise ExerciseError(f"{name} must return (algorithm, config): a name such as \"q_learning\" and "
                            f"a Config; got {chosen!r}")
    algorithm, config = chosen
    try:
        check_algorithm(algorithm)
        capstone_world(config)
    except QLearnError as err:
        raise ExerciseError(f"{name}: {err}") from None
    return algorithm, config


_TRAINED: dict[tuple[str, Config], tuple[TrainingResult, float]] = {}
"""(algorithm, config) -> (result, seconds): train() is reproducible, so the hidden test reuses it."""


def _train(algorithm: str, config: Config) -> tuple[TrainingResult, float, bool]:
    """(result, seconds it took, whether it was trained earlier) for these choices."""
    earlier = (algorithm, config) in _TRAINED
    if not earlier:
        start = time.perf_counter()
        result = train(make_env(config.env_id), config, progress=False, algorithm=algorithm)
        _TRAINED[(algorithm, config)] = (result, time.perf_counter() - start)
    result, seconds = _TRAINED[(algorithm, config)]
    return dataclasses.replace(result, Qtable=result.Qtable.copy()), seconds, earlier


def check_capstone(choose: Callable[[], tuple[str, Config]], *, seed: int = 0) -> CapstoneGrade:
    """Train with your choices, print the grade of the table; ExerciseError below the pass mark.

    choose() returns (algorithm, config) for one capstone world (config.env_id says which);
    the checker trains with train(make_env(config.env_id), config, algorithm=algorithm). With
    seed 0 it grades that table on the evaluation seeds everyone uses. Another seed (the
    graders' hidden tests) evaluates on other seeds and also retrains your choices
    RETRAIN_RUNS times with train_many, seeded by it, and asks the median of the three shares
    to pass as well: one unlucky seed does not fail a good recipe, and one lucky seed does not
    pass a poor one.
    """
    seed = check_range("seed", seed, 0, 4_000, integer=True)
    algorithm, config = _choices(choose)
    result, seconds, earlier = _train(algorithm, config)
    print(f"trained {len(result.episode_returns):,} episodes ({result.episode_lengths.sum():,} steps) "
          f"in {seconds:.1f} s" + (", earlier in this session: the same choices train the same table"
                                    if earlier else ""))
    grade = dataclasses.replace(grade_capstone(result, config, seed=seed), seconds=seconds)
    if grade.share < PASS_SHARE:  # the hints say why; another run of the same choices would not help
        print(grade.report())
        raise ExerciseError(f"{grade.world}: your policy reaches {percent(grade.share)} of the best "
                            f"possible, below the pass mark of {100 * PASS_SHARE:.0f} %; see what held "
                            "you back above")
    if seed:
        world = CAPSTONE_WORLDS[grade.world]
        env = make_env(world.env_id)
        again = train_many(world.env_id, config, RETRAIN_RUNS, algorithm=algorithm, seed=seed)
        shares = tuple(share_of_best(greedy_return(env, Q, world.max_steps), world, grade.best)
                       for Q in again.Qtables)
        grade = dataclasses.replace(grade, retrained=shares)
        if not grade.passed:
            print(grade.report())
            raise ExerciseError(f"{grade.world}: your choices retrained with other seeds reach "
                                f"{' and '.join(percent(s) for s in shares)}: your table passed by the "
                                "luck of its seed, not by its settings")
    print(grade.report())
    return grade


SCORE = "capstone/score"
"""The run summary metric a class sorts its leaderboard by: the mean share over both worlds."""


def log_capstone(grades: Iterable[CapstoneGrade], mode: str = "offline", *,
                 project: str = "qlearn-capstone", entity: str | None = None, name: str | None = None,
                 directory: str | None = None) -> dict:
    """Log one grade per capstone world as one W&B run; returns the run's summary.

    The summary metric SCORE ("capstone/score", the mean of the worlds' shares) is what a
    class sharing one W&B project sorts by. mode: "offline" (default: nothing leaves the
    machine until `wandb sync`), "online" (needs `wandb login`), "auto" or "disabled".
    """
    from ..command.tracking import start_run

    grades = list(grades)
    names = sorted(g.world for g in grades)
    if names != sorted(CAPSTONE_WORLDS):
        raise QLearnError(f"log_capstone needs one grade per world, {', '.join(CAPSTONE_WORLDS)}; got "
                          f"{', '.join(names) or 'none'}")
    summary = {SCORE: float(np.mean([g.share for g in grades]))}
    for g in grades:
        low, high = g.ci95
        summary.update({f"{g.world}/share": g.share, f"{g.world}/greedy_return": g.greedy_return,
                        f"{g.world}/best": g.best, f"{g.world}/estimate": g.estimate,
                        f"{g.world}/ci95_low": low, f"{g.world}/ci95_high": high,
                        f"{g.world}/passed": g.passed})
    config = {g.world: {"algorithm": g.algorithm, **g.config.to_dict()} for g in grades}
    run = start_run(config, mode, project=project, directory=directory, name=name, entity=entity,
                    job_type="capstone")
    try:
        for key, value in summary.items():
            run.summary[key] = value
    finally:
        run.finish()
    return summary
