"""The capstone's measurement, run in a fresh Python process: what check_capstone and log_capstone print.

The learner's kernel hands over plain choices only: a world's name, an algorithm's name, a
Config's values and the check's seed, as JSON on the command line (capstone_launch). This process
makes the world from its pinned id and options, checks its fingerprint, trains the recipe RUNS
times, grades every run exactly and answers in one line of JSON. Nothing the learner's code did
to its own interpreter (Gymnasium's registry, this package's constants, an earlier result)
exists here. With two processors or more, a helper process of the same kind trains half the runs.
"""

from __future__ import annotations

import json
import time

import numpy as np

from ..algorithms import check_algorithm
from ..config import MAX_SEED, Config
from ..course.many_runs import evaluate_many, train_on
from ..course.oracle import best_return, greedy_return, value_iteration
from ..errors import QLearnError, check_range
from .capstone_hints import Run, learning_hints, setting_hints
from .capstone_worlds import (
    CAPSTONE_WORLDS,
    EVAL_EPISODES,
    PASS_SHARE,
    RUNS,
    capstone_env,
    capstone_world,
    share_of_best,
)

MAX_CHECK_SEED = 4_000
"""Largest seed a check takes: seed 0 is the visible check, the others draw new runs."""


def run_seed(config_seed: int, seed: int, run: int) -> int:
    """Run r of check s trains as train_many(..., n_runs=1, seed=run_seed(config.seed, s, r))."""
    return int(np.random.SeedSequence([config_seed, seed, run]).generate_state(1)[0]) % (MAX_SEED + 1)


def train_some(request: dict, runs: list[int], transitions) -> dict[int, dict]:
    """Run -> its table(s), returns and lengths, for the given runs of the request's recipe."""
    config = Config(**request["config"])
    trained = {}
    for r in runs:
        seed = run_seed(config.seed, request["seed"], r)
        one = train_on(transitions, config, 1, request["algorithm"], seed)
        trained[r] = {"tables": one.tables[:, 0].tolist(), "returns": one.episode_returns[0].tolist(),
                      "lengths": one.episode_lengths[0].tolist()}
    return trained


def _collect(request: dict, helper, transitions) -> dict[int, dict]:
    """Every run of the request: the even ones here, the odd ones from the helper, if there is one."""
    runs = list(range(RUNS))
    trained = train_some(request, runs[0::2] if helper else runs, transitions)
    if helper:
        out, err = helper.communicate()
        lines = out.strip().splitlines()
        answer = json.loads(lines[-1]) if lines else {"error": err.strip()[-300:]}
        if "error" in answer:
            raise QLearnError(f"the helper process failed: {answer['error']}")
        trained.update({int(r): v for r, v in answer["trained"].items()})
    return trained


def measure(request: dict, helper=None) -> dict:
    """Train the request's recipe RUNS times on its world and grade every run: a dict ready for JSON.

    helper: a process launched with the same request and "part": "odd", which trains the odd runs.
    """
    world = CAPSTONE_WORLDS[request["world"]]
    algorithm = check_algorithm(request["algorithm"]).name
    config = Config(**request["config"])
    if capstone_world(config) is not world:
        raise QLearnError(f"config.env_id must be {world.env_id} for {world.name}; got {config.env_id!r}")
    seed = check_range("seed", request["seed"], 0, MAX_CHECK_SEED, integer=True)
    env, transitions = capstone_env(world)
    if request.get("part") == "odd":  # a helper: train these runs, and leave the grading to its parent
        return {"trained": train_some(request, list(range(RUNS))[1::2], transitions)}
    start = time.perf_counter()
    trained = _collect({**request, "algorithm": algorithm, "config": config.to_dict()}, helper, transitions)
    seconds = time.perf_counter() - start
    tables = np.array([trained[r]["tables"] for r in range(RUNS)])
    Qtables = tables.mean(axis=1) if tables.shape[1] == 2 else tables[:, 0]  # Double Q: the two tables' mean
    episode_returns = np.array([trained[r]["returns"] for r in range(RUNS)])
    episode_lengths = np.array([trained[r]["lengths"] for r in range(RUNS)])
    best = best_return(env, world.max_steps)
    returns = [greedy_return(env, Q, world.max_steps) for Q in Qtables]
    shares = [share_of_best(value, world, best) for value in returns]
    median = int(np.argsort(shares, kind="stable")[RUNS // 2])
    Q_aimed = value_iteration(env, config.discount_factor)[0]
    aimed = greedy_return(env, Q_aimed, world.max_steps)
    aimed_share = share_of_best(aimed, world, best)
    passed = shares[median] >= PASS_SHARE
    # The hints describe the run that fell short: the median one when the check fails, else the worst.
    hinted = median if not passed else int(np.argmin(shares))
    hints = []
    if shares[hinted] < PASS_SHARE:
        epsilons = config.min_epsilon + (config.max_epsilon - config.min_epsilon) * np.exp(
            -config.decay_rate * np.arange(config.n_training_episodes))
        run = Run(episode_returns[hinted], episode_lengths[hinted], epsilons, Qtables[hinted],
                  shares[hinted])
        hints = (setting_hints(world, config, run, aimed_share, PASS_SHARE)
                 + learning_hints(world, config, run, transitions, env, Q_aimed, aimed_share))
    sampled = evaluate_many(world.env_id, Qtables[median], EVAL_EPISODES, world.max_steps, seed=seed,
                            **world.env_kwargs)[0]
    half = 1.96 * float(sampled.std()) / np.sqrt(EVAL_EPISODES)
    return {"world": world.name, "algorithm": algorithm, "config": config.to_dict(), "seed": seed,
            "run_seeds": [run_seed(config.seed, seed, r) for r in range(RUNS)], "shares": shares,
            "greedy_returns": returns,
            "best": best, "floor": world.floor, "aimed": aimed, "aimed_share": aimed_share,
            "pass_share": PASS_SHARE, "passed": bool(passed), "median_run": median, "hinted_run": hinted,
            "hints": hints, "estimate": float(sampled.mean()), "ci95": [float(sampled.mean()) - half,
                                                                         float(sampled.mean()) + half],
            "seconds": seconds, "returns": episode_returns.tolist(), "lengths": episode_lengths.tolist(),
            "Qtable": Qtables[median].tolist()}


def answer(request: dict, helper=None) -> dict:
    """measure()'s answer to the request, or {"error": ...} naming what to fix."""
    try:
        return measure(request, helper)
    except (QLearnError, KeyError, TypeError, ValueError) as err:
        return {"error": str(err)}
