"""The checker of exercise 8: the whole agent, built from the learner's own functions, on the 4 x 4 lake.

The learner gives a function that makes the world and its settings, `(env, config)`, and their
`train` and `evaluate_agent`. The checker first watches `train` on two short runs of its own
(the loop checks of exercise 5), then checks the world, trains on it with the learner's
settings, and grades the greedy policy exactly from the lake's model (`course.oracle`). The
learner's `evaluate_agent` must give what the same seeded episodes give. When the grade is too
low, what the training run did (how often it reached the goal, its epsilon) says why.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import gymnasium as gym
import numpy as np

from ..config import Config
from ..course import oracle
from ..transitions import transition_table
from ..worlds import make_env
from .judging import (  # private copies of the references: a learner's patch cannot reach them
    ExerciseError,
    call,
    checker,
    close,
    evaluation,
    number,
    passed,
    refuse_the_package,
    tabular,
)
from .loops import short_runs, watch_runs

PARTS = ("initialize_q_table", "epsilon_greedy", "decay_epsilon", "q_learning_update")
"""The learner's functions of exercises 2-5 that its train must call, not the course's."""
LAKE = "FrozenLake-v1"
EVAL_STEPS = 100
"""Steps of a graded episode: FrozenLake's own time limit."""
EVAL_EPISODES = {False: 10, True: 500}
"""Seeded episodes the learner's evaluate_agent plays: the calm lake plays the same one every time."""
PASS_SHARE = 0.7
"""Share of the best possible success the slippery lake's greedy policy must reach."""
TRAIN_TIME_LIMIT = 30.0
"""Seconds the training run on the learner's settings may take."""
SHORTEST_PATH = 6
"""Moves from the start to the goal on the 4 x 4 map."""


class _Tally(gym.Wrapper):
    """Counts the training run's episodes and how many of them reached the goal (a reward of 1)."""

    def __init__(self, env):
        super().__init__(env)
        self.episodes, self.goals = 0, 0

    def reset(self, **kwargs):
        self.episodes += 1
        return self.env.reset(**kwargs)

    def step(self, action):
        new_state, reward, terminated, truncated, info = self.env.step(action)
        self.goals += reward > 0
        return new_state, reward, terminated, truncated, info


def _lake(slippery):
    return make_env(LAKE, is_slippery=slippery)


def _same_model(env, reference):
    mine, theirs = transition_table(env), transition_table(reference)
    return all(np.array_equal(getattr(mine, f), getattr(theirs, f))
               for f in ("prob", "next_state", "reward", "terminated", "start"))


def _check_world(name, env, config, slippery):
    """Raise ExerciseError unless env is the 4 x 4 lake, slippery as asked, and config fits it."""
    if not isinstance(env, gym.Env):
        raise ExerciseError(f"{name} must return (env, config), an environment first; got "
                            f"{type(env).__name__}")
    if not isinstance(config, Config):
        raise ExerciseError(f"{name} must return (env, config) with a Config second; got "
                            f"{type(config).__name__}")
    if getattr(env, "render_mode", None) == "human":
        raise ExerciseError(f"{name} returned a lake with render_mode='human': it draws every step "
                            "in a window, which slows training to a crawl; leave render_mode out")
    world = env.spec.id if env.spec else type(env.unwrapped).__name__
    if world != LAKE:
        raise ExerciseError(f"{name} returned {world}: this exercise is the lake, "
                            f"make_env({LAKE!r}, ...)")
    desc = ["".join(c.decode() for c in row) for row in env.unwrapped.desc]
    if desc != ["".join(c.decode() for c in row) for row in _lake(False).unwrapped.desc]:
        size = f"{len(desc)} x {len(desc[0])}"
        raise ExerciseError(f"{name} returned a {size} lake with another map: this exercise is "
                            "the 4 x 4 one, map_name='4x4' (the default; the 8 x 8 lake is the "
                            "capstone's)")
    if not _same_model(env, _lake(slippery)):
        if _same_model(env, _lake(not slippery)):
            raise ExerciseError(
                f"{name} returned a slippery lake: FrozenLake slips unless told not to, "
                f"make_env({LAKE!r}, is_slippery=False) (or is slippery=False in this check's "
                "call the wrong one?)" if not slippery else
                f"{name} returned a lake that does not slip: this part is about the slippery "
                f"lake, make_env({LAKE!r}) (is_slippery=True is the default)")
        raise ExerciseError(f"{name} returned the lake with other slips or rewards than the "
                            "standard one: leave success_rate and reward_schedule at their "
                            "defaults")
    if config.env_id != LAKE:
        raise ExerciseError(f"config.env_id is {config.env_id!r} (Config's default is the cliff): "
                            f"say which world the settings are for, Config(env_id={LAKE!r}, ...)")
    if config.max_steps < SHORTEST_PATH:
        raise ExerciseError(f"config.max_steps={config.max_steps} cuts every episode before the "
                            f"goal, which is {SHORTEST_PATH} moves from the start: use the lake's "
                            f"own limit, max_steps={EVAL_STEPS}")


def _first_episode_below(config, epsilon):
    """The first training episode whose epsilon is below epsilon, or None."""
    lo, hi, rate = config.min_epsilon, config.max_epsilon, config.decay_rate
    if lo >= epsilon or rate == 0:
        return None if hi >= epsilon else 0
    episode = math.ceil(math.log((hi - lo) / (epsilon - lo)) / rate) if hi > epsilon else 0
    return episode if episode < config.n_training_episodes else None


def _why(tally, config, table, reference, slippery):
    """What the training run tells about a greedy policy that succeeds too rarely."""
    n = config.n_training_episodes
    low = _first_episode_below(config, 0.1)
    schedule = ("" if low is None else f" Your epsilon is below 0.1 from episode {low} on "
                f"(decay_rate={config.decay_rate:g}).")
    if tally.goals == 0:
        once_in = 1 / oracle.random_return(reference, min(config.max_steps, EVAL_STEPS))
        return (f"in its {n} training episodes your agent never reached the goal, so its table "
                f"is all zeros and the greedy policy just walks left. The goal pays the only "
                f"reward, and random moves find it about once in {once_in:.0f} episodes."
                + (f" {n} episodes are too few for that: train more episodes."
                   if n < 3 * once_in else
                   f"{schedule} Explore for longer: a smaller decay_rate, or more episodes."))
    timeouts = oracle.timeout_share(reference, table, EVAL_STEPS)
    if config.discount_factor == 1 and timeouts > 0:
        return ("with discount_factor=1 a detour is worth as much as the shortest way: every "
                "move that reaches the goal some day is worth 1, so greedy moves can go round in "
                f"circles ({timeouts:.0%} of greedy episodes run out of {EVAL_STEPS} steps). Use "
                "a discount below 1, such as 0.95 or 0.99")
    if slippery and config.learning_rate >= 0.5:
        return (f"a step size of {config.learning_rate:g} moves each value most of the way to "
                "the latest slip's outcome, so the table jumps instead of averaging the slips. "
                "Use a small one, such as 0.1, with a few thousand episodes")
    return (f"your agent reached the goal in {tally.goals} of its {n} training episodes, too "
            f"few for the values to settle back to the start.{schedule} Explore for longer (a "
            "smaller decay_rate) or train more episodes")


def _greedy_moves(table):
    """Moves the greedy policy takes from the start to the goal on the calm lake."""
    env = _lake(False)
    state, _ = env.reset()
    for move in range(1, EVAL_STEPS + 1):
        state, reward, terminated, truncated, _ = env.step(tabular.greedy_action(table, state))
        if terminated or truncated:
            return move
    return EVAL_STEPS


def _check_evaluation(evaluate_agent, table, slippery):
    """The learner's evaluate_agent on the checker's seeded episodes, against the package's."""
    n = EVAL_EPISODES[slippery]
    seeds = list(range(n))
    got = call(evaluate_agent, _lake(slippery), EVAL_STEPS, n, table.copy(), seeds, seconds=10)
    if not (isinstance(got, (tuple, list)) and len(got) == 2 and None not in map(number, got)):
        raise ExerciseError(f"evaluate_agent must return (mean_reward, std_reward); got {got!r}")
    got = tuple(number(x) for x in got)
    want = evaluation.evaluate_agent(_lake(slippery), EVAL_STEPS, n, table, seeds)
    if close(got, want):
        return got[0]
    other = evaluation.evaluate_agent(_lake(not slippery), EVAL_STEPS, n, table, seeds)
    if close(got, other) and not close(other, want):
        raise ExerciseError("your evaluate_agent played another world than the env it was given "
                            "(a make_env inside it?): play the env argument")
    raise ExerciseError(f"on {n} episodes seeded 0 to {n - 1}, your evaluate_agent gave "
                        f"({got[0]:.4g}, {got[1]:.4g}) for the trained table; the same episodes "
                        f"give ({want[0]:.4g}, {want[1]:.4g}): run exercise 6's "
                        "check_evaluate_agent on it")


def _check_evaluation_on_slips(evaluate_agent, table):
    """The calm lake's table played on the slippery lake: a perfect agent's (1.0, 0.0) cannot be
    returned without playing (a constant evaluate_agent would pass the calm lake alone)."""
    n = EVAL_EPISODES[True]
    got = call(evaluate_agent, _lake(True), EVAL_STEPS, n, table.copy(), list(range(n)), seconds=10)
    want = evaluation.evaluate_agent(_lake(True), EVAL_STEPS, n, table, list(range(n)))
    ok = isinstance(got, (tuple, list)) and len(got) == 2 and None not in map(number, got)
    if not (ok and close(tuple(number(x) for x in got), want)):
        raise ExerciseError(f"your evaluate_agent gave {got!r} for your calm lake's table played on "
                            f"the slippery lake ({n} episodes seeded 0 to {n - 1}); they give "
                            f"({want[0]:.4g}, {want[1]:.4g}): run exercise 6's check_evaluate_agent "
                            "on your evaluate_agent, it names the mistake")


@checker
def check_frozen_lake(make_lake: Callable, train: Callable, evaluate_agent: Callable, *,
                      slippery: bool, seed: int = 0) -> None:
    """make_lake() -> (env, config): the learner's train and evaluate_agent, graded on that lake."""
    name = getattr(make_lake, "__name__", "your function")
    refuse_the_package(train, "train")
    refuse_the_package(evaluate_agent, "evaluate_agent")
    for part in PARTS:  # the exercise: the whole agent from the learner's own functions
        try:
            refuse_the_package(train, part)
        except ExerciseError:
            raise ExerciseError(f"your train calls the course's own {part}: this exercise builds the "
                                f"agent from your functions, so paste your {part} in the first cell "
                                "and call that one") from None
    # The loop first, on the checker's own short runs: a wrong loop is named before any grade.
    watch_runs(train, short_runs(seed), seed)
    made = call(make_lake)
    if not (isinstance(made, tuple) and len(made) == 2):
        raise ExerciseError(f"{name} must return a pair (env, config); got {made!r}")
    env, config = made
    _check_world(name, env, config, slippery)
    tally = _Tally(env)
    table = call(train, tally, config, np.random.default_rng(config.seed), seconds=TRAIN_TIME_LIMIT,
                 stuck=lambda: f" after {tally.episodes} of your {config.n_training_episodes} "
                               "episodes: train fewer")
    if not (isinstance(table, np.ndarray) and table.shape == (16, 4)):
        raise ExerciseError(f"train must return the Q-table, an array of shape (16, 4); got "
                            f"{getattr(table, 'shape', type(table).__name__)}")
    reference = _lake(slippery)
    success = oracle.greedy_return(reference, table, EVAL_STEPS)
    best = oracle.best_return(reference, EVAL_STEPS)
    mark = 1 - 1e-9 if not slippery else PASS_SHARE * best
    if success < mark:
        what = ("never reaches the goal" if success == 0 else
                f"reaches the goal in {success:.1%} of episodes"
                + (", not every time" if not slippery else f", below the pass mark of {mark:.1%} "
                   f"({PASS_SHARE:.0%} of the best possible, {best:.1%})"))
        raise ExerciseError(f"your greedy policy {what}: {_why(tally, config, table, reference, slippery)}")
    measured = _check_evaluation(evaluate_agent, table, slippery)
    n = EVAL_EPISODES[slippery]
    if not slippery:
        _check_evaluation_on_slips(evaluate_agent, table)
        passed("calm_lake", f"your agent reaches the goal every time, in {_greedy_moves(table)} moves "
                     f"(the shortest way: {SHORTEST_PATH}); your evaluate_agent agrees, "
                     f"{measured:.0%}")
        return
    passed("slippery_lake", f"your evaluate_agent measures {measured:.1%} over {n} episodes; exactly, your "
                 f"greedy policy succeeds {success:.1%} of the time, {success / best:.0%} of the "
                 f"best possible {best:.1%} (random moves: "
                 f"{oracle.random_return(reference, EVAL_STEPS):.1%})")

