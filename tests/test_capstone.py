"""The capstone's grade: exact optima against a from-scratch reference, hints from the learner's own data."""

import math

import numpy as np
import pytest

from qlearn_helpers import Config, QLearnError, make_env, train
from qlearn_helpers.course.many_runs import evaluate_many, train_many
from qlearn_helpers.course.oracle import (
    best_return,
    greedy_return,
    random_return,
    timeout_share,
    value_iteration,
)
from qlearn_helpers.grading import ExerciseError
from qlearn_helpers.grading.capstone import (
    CAPSTONE_WORLDS,
    EVAL_EPISODES,
    PASS_SHARE,
    SCORE,
    check_capstone,
    grade_capstone,
    log_capstone,
    share_of_best,
)
from qlearn_helpers.training import TrainingResult

LAKE, TAXI = CAPSTONE_WORLDS["FrozenLake8x8"], CAPSTONE_WORLDS["Taxi"]


def pct(share):
    """A share as the report shows it: rounded down to 0.1 %, so only the best itself shows 100.0 %."""
    return f"{math.floor(round(1000 * share, 6)) / 10:.1f} %"


def reference_best(env, steps):
    """Finite-horizon optimum straight from env.unwrapped.P, in plain Python."""
    P, n = env.unwrapped.P, env.observation_space.n
    V = [0.0] * n
    for _ in range(steps):
        V = [max(sum(p * (r + (0.0 if done else V[s2])) for p, s2, r, done in P[s][a]) for a in P[s])
             for s in range(n)]
    return sum(float(w) * v for w, v in zip(env.unwrapped.initial_state_distrib, V))


def result_of(config, Qtable, returns=None, lengths=None, epsilons=None, algorithm="q_learning"):
    """A TrainingResult as train() would give it, with chosen training series."""
    n = config.n_training_episodes
    returns = np.zeros(n) if returns is None else np.asarray(returns, float)
    lengths = np.full(n, 50) if lengths is None else np.asarray(lengths)
    epsilons = np.full(n, config.max_epsilon) if epsilons is None else np.asarray(epsilons, float)
    return TrainingResult(Qtable, returns, lengths, np.zeros(int(lengths.sum())), epsilons, algorithm)


@pytest.fixture(scope="module")
def lake():
    return make_env(LAKE.env_id)


@pytest.fixture(scope="module")
def lake_star(lake):
    return value_iteration(lake, 0.997)[0]


def test_best_return_matches_a_plain_python_reference():
    for env_id, kwargs, steps in [("FrozenLake-v1", {}, 100), ("FrozenLake8x8-v1", {}, 200),
                                  (TAXI.env_id, {}, 30), ("CliffWalking-v1", {}, 20)]:
        env = make_env(env_id, **kwargs)
        assert best_return(env, steps) == pytest.approx(reference_best(env, steps), abs=1e-12)


def test_best_return_by_hand_on_the_plain_lake_and_the_cliff():
    lake = make_env("FrozenLake-v1", is_slippery=False)
    assert best_return(lake, 5) == 0.0 and best_return(lake, 6) == 1.0  # the goal is 6 moves away
    assert best_return(make_env("CliffWalking-v1"), 99) == -13.0


def test_no_greedy_table_beats_the_best_within_the_cap(lake):
    best = best_return(lake, 200)
    for gamma in (0.9, 0.99, 0.995, 0.997, 1.0):
        assert greedy_return(lake, value_iteration(lake, gamma)[0], 200) <= best + 1e-12
    taxi = make_env(TAXI.env_id)
    assert greedy_return(taxi, value_iteration(taxi, 1.0)[0], 200) == pytest.approx(best_return(taxi, 200))


def test_random_return_agrees_with_sampled_random_play():
    env = make_env("FrozenLake-v1")
    rng = np.random.default_rng(0)
    totals = []
    for episode in range(4_000):
        env.reset(seed=episode)
        total = 0.0
        for _ in range(30):
            _, reward, terminated, _, _ = env.step(int(rng.integers(4)))
            total += reward
            if terminated:
                break
        totals.append(total)
    assert abs(np.mean(totals) - random_return(env, 30)) < 4.5 * np.std(totals) / np.sqrt(len(totals))
    assert random_return(make_env(TAXI.env_id), 200) < -700  # illegal pick-ups and drop-offs, -10 each


def test_timeout_share_of_a_wall_pusher_a_solver_and_a_sampled_policy(lake, lake_star):
    left = np.zeros((64, 4))  # action 0, left: from the start it only pushes the wall
    assert timeout_share(lake, left, 200) == pytest.approx(1.0)  # column 0 has no hole to slip into
    plain = make_env("FrozenLake-v1", is_slippery=False)
    assert timeout_share(plain, value_iteration(plain, 0.9)[0], 100) == 0.0
    Q = np.random.default_rng(3).random((64, 4))
    lengths = []
    for episode in range(3_000):  # a still-running episode after 40 steps is a time-out
        state, _ = lake.reset(seed=episode)
        for step in range(40):  # noqa: B007 (its last value is the length)
            state, _, terminated, _, _ = lake.step(int(Q[state].argmax()))
            if terminated:
                break
        lengths.append(step + 1 if terminated else 41)
    sampled = np.mean(np.array(lengths) > 40)
    assert abs(sampled - timeout_share(lake, Q, 40)) < 4.5 * np.sqrt(sampled * (1 - sampled) / 3_000) + 1e-9


def test_shares_are_shown_rounded_down():
    from qlearn_helpers.grading.capstone import percent

    assert [percent(x) for x in (0.9996, 1.0, 1.0000000000000115, 0.95, -0.0004)] == [
        "99.9 %", "100.0 %", "100.0 %", "95.0 %", "-0.1 %"]


def test_the_share_is_zero_at_the_floor_and_one_at_the_best():
    assert share_of_best(TAXI.floor, TAXI, 7.93) == 0.0 and share_of_best(7.93, TAXI, 7.93) == 1.0
    assert share_of_best(-2.465, TAXI, 7.93) == pytest.approx(0.95, abs=1e-3)
    assert share_of_best(0.5, LAKE, 1.0) == 0.5
    assert LAKE.floor == 0 and TAXI.floor == -TAXI.max_steps  # a step costs -1 in Taxi, 0 on the lake


def test_the_exact_optimal_table_is_graded_exactly_and_sampled_within_its_interval(lake, lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.997, max_steps=200)
    grade = grade_capstone(result_of(config, lake_star, returns=np.ones(10)), config)
    exact = greedy_return(lake, lake_star, 200)
    assert grade.greedy_return == exact and grade.best == pytest.approx(reference_best(lake, 200))
    assert grade.share == pytest.approx(exact / grade.best) and grade.perfect_table == exact
    half = (grade.ci95[1] - grade.ci95[0]) / 2
    assert grade.ci95[0] < exact < grade.ci95[1] and 0.01 < half < 0.03
    assert grade.eval_seeds == (0, EVAL_EPISODES - 1)
    assert grade_capstone(result_of(config, lake_star), config, seed=2).eval_seeds[0] == 2_000_000
    assert grade.passed and grade.hints == ()


def test_the_sampled_estimate_uses_the_fixed_seeds(lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.997, max_steps=200)
    a = grade_capstone(result_of(config, lake_star), config)
    b = grade_capstone(result_of(config, lake_star.copy()), config)
    c = grade_capstone(result_of(config, lake_star), config, seed=1)
    assert a.estimate == b.estimate and a.estimate != c.estimate


@pytest.fixture
def quick(monkeypatch):
    """Hints do not depend on the sampled estimate: sample 50 episodes instead of 1,000."""
    from qlearn_helpers.grading import capstone

    monkeypatch.setattr(capstone, "EVAL_EPISODES", 50)


def hints_of(config, Qtable, **series):
    return " | ".join(grade_capstone(result_of(config, Qtable, **series), config).hints)


def test_a_low_discount_is_named_with_its_own_ceiling(quick, lake):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.95, max_steps=200)
    Q = value_iteration(lake, 0.95)[0]
    ceiling = greedy_return(lake, Q, 200) / best_return(lake, 200)
    assert f"discount_factor=0.95 reaches only {pct(ceiling)}" in hints_of(config, Q)
    assert "discount" not in hints_of(config.replace(discount_factor=0.997), value_iteration(lake, 0.997)[0])


def test_a_short_training_cap_is_named_with_the_share_of_episodes_it_cut(quick, lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.997, max_steps=100)
    lengths = [100] * 3 + [40] * 7
    assert "max_steps=100 while the world allows 200: 30 % of your training" in hints_of(
        config, lake_star, lengths=lengths)


def test_epsilon_decayed_before_the_goal_was_found_is_named_with_its_numbers(quick):
    config = Config(env_id=LAKE.env_id, n_training_episodes=2_000, decay_rate=0.005, discount_factor=0.997,
                    max_steps=200)
    epsilons = np.exp(-0.005 * np.arange(2_000))
    k = int(np.flatnonzero(epsilons < 0.1)[0])
    returns = np.zeros(2_000)
    returns[[5, 300]] = 1.0
    text = hints_of(config, np.zeros((64, 4)), returns=returns, epsilons=epsilons)
    assert f"below 0.1 by episode {k:,}, and by then the agent had reached the goal only 2 times" in text
    # all zeros: it pushes the wall at the start, far more often than the optimal table runs out the clock
    assert "runs out the clock in 100.0 % of episodes, a perfect table with your discount in 10.3 %" in text
    returns[:k] = 1.0  # found the goal often enough while exploring: that was not the trouble
    assert "decayed too fast" not in hints_of(config, np.zeros((64, 4)), returns=returns, epsilons=epsilons)
    optimistic = config.replace(initial_value=1.0)
    assert "decayed too fast" not in hints_of(optimistic, np.zeros((64, 4)), epsilons=epsilons)


def test_a_reward_still_rising_at_the_end_says_train_longer(quick):
    config = Config(env_id=TAXI.env_id, n_training_episodes=1_000, max_epsilon=0.05, min_epsilon=0.05,
                    max_steps=200)
    Q = np.zeros((500, 6))
    rng = np.random.default_rng(0)
    rising = np.concatenate([rng.normal(-50, 5, 900), rng.normal(-20, 5, 100)])
    assert "still rising at the end" in hints_of(config, Q, returns=rising)
    flat = rng.normal(-20, 5, 1_000)
    assert "still rising" not in hints_of(config, Q, returns=flat)


def test_a_noisy_lake_curve_still_climbing_says_train_longer_and_a_level_one_does_not(quick, lake):
    config = Config(env_id=LAKE.env_id, n_training_episodes=1_500, discount_factor=0.997, max_steps=200,
                    max_epsilon=0.0, min_epsilon=0.0, initial_value=1.0)
    rng = np.random.default_rng(1)
    Q = np.zeros((64, 4))
    climbing = (rng.random(1_500) < np.linspace(0.1, 0.55, 1_500)).astype(float)  # 0/1, like the lake's
    assert "still rising at the end" in hints_of(config, Q, returns=climbing)
    for seed in range(5):
        level = (np.random.default_rng(seed).random(1_500) < 0.85).astype(float)
        assert "still rising" not in hints_of(config, Q, returns=level)


def test_good_lake_settings_trained_too_briefly_are_told_too_few_episodes(quick, lake):
    config = Config(env_id=LAKE.env_id, n_training_episodes=1_500, learning_rate=0.05, discount_factor=0.997,
                    max_steps=200, max_epsilon=0.0, min_epsilon=0.0, decay_rate=0.0, initial_value=1.0,
                    seed=1)  # the solution's settings with 1,500 episodes instead of 12,000
    grade = grade_capstone(train(lake, config, progress=False), config)
    assert grade.share < 0.8
    assert grade.hints[0].startswith("too few episodes: your training reward was still rising at the end")


def test_a_high_step_size_is_named_on_a_slippery_world_only_when_learning_fell_short(quick, lake, lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=100, learning_rate=0.7, discount_factor=0.997,
                    max_steps=200, max_epsilon=0.05, min_epsilon=0.05)
    returns = np.ones(100)
    worse = lake_star + np.random.default_rng(3).normal(0, 0.002, lake_star.shape)  # values that jump
    assert greedy_return(lake, worse, 200) < greedy_return(lake, lake_star, 200) - 0.02
    assert "learning_rate=0.7 is high for a slippery world" in hints_of(config, worse, returns=returns)
    assert "learning_rate" not in hints_of(config, lake_star, returns=returns)
    assert "learning_rate" not in hints_of(config.replace(learning_rate=0.1), worse, returns=returns)


def test_optimism_with_no_discount_is_named_when_episodes_run_to_the_cap(quick, lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=1.0, initial_value=1.0,
                    max_steps=200, max_epsilon=0.0, min_epsilon=0.0)
    assert "discount 1, a move that keeps you in place" in hints_of(config, np.ones((64, 4)),
                                                                     lengths=[200] * 10)
    assert "keeps you in place" not in hints_of(config, np.ones((64, 4)), lengths=[60] * 10)


def taxi_recipe(**changes):
    config = Config(env_id=TAXI.env_id, n_training_episodes=2_000, learning_rate=0.7, discount_factor=0.95,
                    decay_rate=0.003, min_epsilon=0.01, max_steps=200).replace(**changes)

    def taxi_choices():
        return "q_learning", config
    return taxi_choices


def test_check_capstone_trains_the_choices_and_passes_a_good_recipe_and_its_retrained_copies(capsys):
    choices = taxi_recipe()
    grade = check_capstone(choices, seed=1)
    shown = capsys.readouterr().out
    assert grade.passed and len(grade.retrained) == 2 and min(grade.retrained) >= PASS_SHARE
    assert f"✓ your policy reaches {pct(grade.share)} of the best possible" in shown
    assert "trained 2,000 episodes" in shown and "retrained with 2 other seeds" in shown
    assert repr(grade).endswith("passed)") and grade.seconds > 0
    expected = train(make_env(TAXI.env_id), choices()[1], progress=False)
    assert np.array_equal(grade.result.Qtable, expected.Qtable)  # the table train() gives these choices


def test_the_hidden_test_reuses_the_visible_training(monkeypatch, capsys):
    from qlearn_helpers.grading import capstone

    calls = []
    monkeypatch.setattr(capstone, "train", lambda *a, **k: calls.append(1) or train(*a, **k))
    choices = taxi_recipe(n_training_episodes=1_500)
    first = check_capstone(choices)
    first.result.Qtable[:] = 0  # what the learner does with the grade does not reach the cache
    second = check_capstone(choices, seed=1)
    assert len(calls) == 1 and second.share == first.share and second.result.Qtable.any()


def test_a_recipe_that_passed_by_the_luck_of_its_seed_fails_the_hidden_test(capsys):
    lucky = taxi_recipe(n_training_episodes=700, seed=3)  # passes with seed 3; most seeds do not
    assert check_capstone(lucky).share >= PASS_SHARE
    with pytest.raises(ExerciseError, match="passed by the luck of its seed, not by its settings"):
        check_capstone(lucky, seed=1)
    assert "the median with yours is" in capsys.readouterr().out


def test_below_the_pass_mark_raises_with_the_report_printed(capsys):
    with pytest.raises(ExerciseError, match=r"Taxi: your policy reaches .* below the pass mark of 95 %"):
        check_capstone(taxi_recipe(n_training_episodes=300))
    shown = capsys.readouterr().out
    assert "✗ your policy reaches" in shown and "what held you back" in shown


def test_choices_not_written_or_wrong_are_named_before_any_training():
    def lake_choices():
        raise NotImplementedError

    with pytest.raises(ExerciseError, match="lake_choices is not written yet"):
        check_capstone(lake_choices)
    lake = Config(env_id=LAKE.env_id, max_steps=200)
    for returned, message in [(lake, "must return .algorithm, config."),
                              (("q_learning", {"env_id": LAKE.env_id}), "must return"),
                              (("qlearning", lake), "algorithm must be one of q_learning, sarsa"),
                              (("sarsa", Config()), "capstone's worlds")]:
        with pytest.raises(ExerciseError, match=message):
            check_capstone(lambda returned=returned: returned)
    with pytest.raises(ExerciseError, match="calling <lambda> raised ZeroDivisionError"):
        check_capstone(lambda: 1 / 0)


def test_bad_inputs_are_refused_before_any_grading(lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, max_steps=200)
    with pytest.raises(QLearnError, match="capstone's worlds, FrozenLake8x8-v1, Taxi"):
        grade_capstone(result_of(config, np.zeros((48, 4))), Config(n_training_episodes=10))
    many = train_many(LAKE.env_id, config, 2, seed=0)
    with pytest.raises(QLearnError, match="what train.env, config, algorithm=.... returned, got ManyResult"):
        grade_capstone(many, config)
    with pytest.raises(QLearnError, match="n_training_episodes=20, the result has 10 episodes"):
        grade_capstone(result_of(config, lake_star), config.replace(n_training_episodes=20))
    with pytest.raises(QLearnError, match="seed must be an integer"):
        grade_capstone(result_of(config, lake_star), config, seed=-1)
    with pytest.raises(QLearnError, match="Qtable must have shape"):
        grade_capstone(result_of(config, np.zeros((16, 4))), config)


class RecordingRun:
    """Stands in for a wandb Run: keeps its summary and whether it was finished."""

    def __init__(self, **init):
        self.init, self.summary, self.finished = init, {}, False

    def finish(self):
        self.finished = True


@pytest.fixture(scope="module")
def two_grades(lake_star):
    lake_config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.997, max_steps=200)
    taxi_config = Config(env_id=TAXI.env_id, n_training_episodes=10, max_steps=200)
    taxi_star = value_iteration(make_env(TAXI.env_id), 1.0)[0]
    return [grade_capstone(result_of(lake_config, lake_star), lake_config),
            grade_capstone(result_of(taxi_config, taxi_star), taxi_config)]


def test_log_capstone_puts_the_score_in_the_summary_offline_by_default(monkeypatch, tmp_path, two_grades):
    import wandb

    monkeypatch.chdir(tmp_path)  # the run's folder defaults to the working directory
    runs = []
    monkeypatch.setattr(wandb, "init", lambda **init: runs.append(RecordingRun(**init)) or runs[-1])
    summary = log_capstone(two_grades, project="class-2026", entity="our-class", name="ada")
    [run] = runs
    assert run.finished and run.init["mode"] == "offline" and run.init["project"] == "class-2026"
    assert run.init["entity"] == "our-class" and run.init["name"] == "ada"
    assert run.summary == summary
    assert summary[SCORE] == pytest.approx((two_grades[0].share + two_grades[1].share) / 2)
    assert summary["Taxi/share"] == pytest.approx(1.0) and summary["FrozenLake8x8/passed"]
    assert run.init["config"]["FrozenLake8x8"]["discount_factor"] == 0.997
    assert run.init["config"]["Taxi"]["algorithm"] == "q_learning"


def test_log_capstone_really_writes_an_offline_run(tmp_path, two_grades):
    log_capstone(two_grades, directory=str(tmp_path))
    [folder] = (tmp_path / "wandb").glob("offline-run-*")
    assert list(folder.glob("*.wandb")), "the offline run holds its data file"


def test_log_capstone_needs_one_grade_per_world(two_grades):
    with pytest.raises(QLearnError, match="one grade per world, FrozenLake8x8, Taxi; got Taxi"):
        log_capstone(two_grades[1:])
    with pytest.raises(QLearnError, match="got FrozenLake8x8, FrozenLake8x8"):
        log_capstone([two_grades[0], two_grades[0]])


def test_the_grade_of_a_table_agrees_with_evaluate_many(lake_star):
    config = Config(env_id=LAKE.env_id, n_training_episodes=10, discount_factor=0.997, max_steps=200)
    grade = grade_capstone(result_of(config, lake_star), config)
    many = evaluate_many(LAKE.env_id, lake_star, 20_000, 200, seed=5).mean()
    assert abs(many - grade.greedy_return) < 4.5 * np.sqrt(0.9 * 0.1 / 20_000)
