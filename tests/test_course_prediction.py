"""Chapter 4's course functions: policies as tables, exact policy evaluation, MC and TD(0) prediction.

Checked against numbers worked by hand, an independent linear solve, and the chapter's claims."""

import numpy as np
import pytest
from gymnasium.wrappers import TimeLimit

from qlearn_helpers import QLearnError, make_env, transition_table
from qlearn_helpers.course import prediction as pred
from qlearn_helpers.course.oracle import bellman_q

CLIFF = make_env("CliffWalking-v1")
UP = pred.soft_policy(np.zeros(48, dtype=int), 4, 0.0)


def walk(route):
    """The states the route's base actions visit from the start, following the model."""
    model, state, seen = transition_table(CLIFF), 36, [36]
    while not model.terminated[state, route[state], 0] and len(seen) < 100:
        state = int(model.next_state[state, route[state], 0])
        seen.append(state)
    return seen


def test_a_soft_policy_gives_the_base_action_the_rest():
    policy = pred.soft_policy([0, 2, 1], 4, 0.2)
    np.testing.assert_allclose(policy[1], [0.05, 0.05, 0.85, 0.05])
    np.testing.assert_allclose(policy.sum(axis=1), 1)
    with pytest.raises(QLearnError, match="epsilon"):
        pred.soft_policy([0], 4, 1.5)
    with pytest.raises(QLearnError, match="base_actions"):
        pred.soft_policy([4], 4, 0.1)


def test_the_routes_reach_the_goal_the_long_way_and_the_short_way():
    assert len(walk(pred.cliff_route("top"))) - 1 == 16  # 16 moves before the step into the goal
    assert len(walk(pred.cliff_route("edge"))) - 1 == 12
    assert pred.cliff_walker(0.1)[36].tolist() == [0.925, 0.025, 0.025, 0.025]
    with pytest.raises(QLearnError, match="route"):
        pred.cliff_route("middle")


def linear_solve(policy, gamma):
    """V^pi on the 37 cells one can stand on, from (I - gamma P_pi) V = r_pi (numpy's solver)."""
    model = transition_table(CLIFF)
    cells = [*range(36), 36]
    index = {s: i for i, s in enumerate(cells)}
    A, b = np.eye(len(cells)), np.zeros(len(cells))
    for s in cells:
        for a in range(4):
            p, s2, r, end = (model.prob[s, a, 0], int(model.next_state[s, a, 0]), model.reward[s, a, 0],
                             model.terminated[s, a, 0])
            b[index[s]] += policy[s, a] * p * r
            if not end:
                A[index[s], index[s2]] -= gamma * policy[s, a] * p
    return dict(zip(cells, np.linalg.solve(A, b)))


@pytest.mark.parametrize("gamma", [1.0, 0.95, 0.5])
def test_policy_evaluation_agrees_with_a_linear_solve_and_with_its_own_equation(gamma):
    walker = pred.cliff_walker(0.1)
    V = pred.policy_evaluation(CLIFF, walker, gamma)
    for s, value in linear_solve(walker, gamma).items():
        assert V[s] == pytest.approx(value, abs=1e-8)
    residual = V - (walker * bellman_q(transition_table(CLIFF), V, gamma)).sum(axis=1)
    assert np.abs(residual).max() < 1e-9


def test_the_chapters_values():
    assert pred.policy_evaluation(CLIFF, pred.cliff_walker(0.1), 1.0)[36] == pytest.approx(-22.2728, abs=1e-4)
    assert pred.policy_evaluation(CLIFF, pred.cliff_walker(0.1, "edge"), 1.0)[36] == pytest.approx(
        -45.8033, abs=1e-4)
    assert pred.policy_evaluation(CLIFF, pred.cliff_walker(0.0, "edge"), 1.0)[36] == pytest.approx(-13)
    assert pred.policy_evaluation(CLIFF, pred.cliff_walker(0.0), 1.0)[36] == pytest.approx(-17)


def test_a_policy_that_never_ends_has_no_value_without_a_discount():
    with pytest.raises(QLearnError, match="discount_factor below 1"):
        pred.policy_evaluation(CLIFF, UP, 1.0, max_iterations=2_000)
    np.testing.assert_allclose(pred.policy_evaluation(CLIFF, UP, 0.95)[[36, 24, 12, 0]], -20, atol=1e-8)


def test_the_sweeps_start_at_zero_and_settle_on_the_values():
    walker = pred.cliff_walker(0.1)
    sweeps = pred.evaluation_sweeps(CLIFF, walker, 1.0, 120)
    assert sweeps.shape == (121, 48) and not sweeps[0].any()
    assert np.all(np.diff(sweeps[:, 36]) <= 1e-12), "from zero, every sweep adds cost"
    np.testing.assert_allclose(sweeps[-1], pred.policy_evaluation(CLIFF, walker, 1.0), atol=1e-9)


def test_a_bad_policy_is_refused_with_its_name():
    with pytest.raises(QLearnError, match="shape"):
        pred.policy_evaluation(CLIFF, np.full((16, 4), 0.25), 0.9)
    with pytest.raises(QLearnError, match="probabilities"):
        pred.td0_prediction(CLIFF, np.full((48, 4), 0.3), 1, 0.1, 0.9, np.random.default_rng(0))
    with pytest.raises(QLearnError, match="learning_rate"):
        pred.td0_prediction(CLIFF, UP, 1, 0.0, 0.9, np.random.default_rng(0))
    with pytest.raises(QLearnError, match="max_steps"):
        pred.mc_prediction(CLIFF, UP, 1, 0.9, np.random.default_rng(0), max_steps=0)


def test_td0_by_hand():
    V = pred.td0_prediction(CLIFF, UP, 2, 0.5, 0.9, np.random.default_rng(0), max_steps=3)
    # episode 1: 36 -> 24 -> 12 -> 0, each -1 towards a next value of 0: V = -0.5 on all three;
    # episode 2: V(36) += 0.5 * (-1 + 0.9 * (-0.5) + 0.5), and so on; V(0) is never updated.
    assert V[36] == pytest.approx(-0.975) and V[24] == pytest.approx(-0.975)
    assert V[12] == pytest.approx(-0.75) and V[0] == 0


class Ends(TimeLimit):
    """CliffWalking where a fall also ends the episode, within a time limit."""

    def step(self, action):
        state, reward, terminated, truncated, info = super().step(action)
        return state, reward, terminated or reward == -100, truncated, info


def reference(env, policy, n, lr, gamma, rng, max_steps):
    """TD(0) written from the book's box, drawing with rng.choice."""
    V = np.zeros(env.observation_space.n)
    for _ in range(n):
        state, _ = env.reset()
        for _ in range(max_steps):
            action = rng.choice(4, p=policy[state])
            new_state, reward, terminated, truncated, _ = env.step(action)
            V[state] += lr * ((reward if terminated else reward + gamma * V[new_state]) - V[state])
            state = new_state
            if terminated or truncated:
                break
    return V


@pytest.mark.parametrize("world", ["plain", "slippery", "ends", "limit"])
def test_td0_matches_the_book_on_every_kind_of_end(world):
    def make():
        return {"plain": lambda: make_env("CliffWalking-v1"),
                "slippery": lambda: make_env("CliffWalkingSlippery-v1"),
                "ends": lambda: Ends(make_env("CliffWalking-v1"), 1000),
                "limit": lambda: TimeLimit(make_env("CliffWalking-v1"), 7)}[world]()
    policy = pred.cliff_walker(0.3)
    a, b = make(), make()
    a.reset(seed=3)
    b.reset(seed=3)
    np.testing.assert_array_equal(pred.td0_prediction(a, policy, 30, 0.4, 0.9, np.random.default_rng(1), 40),
                                  reference(b, policy, 30, 0.4, 0.9, np.random.default_rng(1), 40))


def test_mc_by_hand_first_visit_and_average():
    V = pred.mc_prediction(CLIFF, UP, 1, 0.5, np.random.default_rng(0), max_steps=5)
    # states 36, 24, 12, 0, 0 with -1 each: G = -1.9375, -1.875, -1.75, then -1.5 at 0's first visit
    np.testing.assert_allclose(V[[36, 24, 12, 0]], [-1.9375, -1.875, -1.75, -1.5])
    alpha = pred.mc_prediction(CLIFF, UP, 1, 0.5, np.random.default_rng(0), 5, learning_rate=0.5)
    np.testing.assert_allclose(alpha[[36, 24, 12, 0]], [-0.96875, -0.9375, -0.875, -0.75])


def test_one_episode_of_a_fixed_path_is_exact_for_mc():
    straight = pred.cliff_walker(0.0, "edge")
    V_true = pred.policy_evaluation(CLIFF, straight, 1.0)
    errors = pred.prediction_errors(pred.mc_prediction, lambda: make_env("CliffWalking-v1"), straight, V_true,
                                    [36, *range(24, 36)], 3, [0, 1], discount_factor=1.0, max_steps=50)
    assert errors.shape == (2, 3) and np.abs(errors).max() < 1e-9


class Recorder(TimeLimit):
    def step(self, action):
        self.steps.append(int(action))
        return super().step(action)


def test_mc_and_td_see_the_same_episodes_with_the_same_seed():
    seen = []
    for method, extra in ((pred.mc_prediction, {}), (pred.td0_prediction, {"learning_rate": 0.2})):
        env = Recorder(make_env("CliffWalkingSlippery-v1"), 1000)
        env.steps = []
        env.reset(seed=5)
        method(env, pred.cliff_walker(0.2), 10, discount_factor=0.9, rng=np.random.default_rng(2),
               max_steps=60, **extra)
        seen.append(env.steps)
    assert seen[0] == seen[1] and len(seen[0]) > 100


def test_mc_beats_td_on_the_walker_as_the_chapter_says():
    walker = pred.cliff_walker(0.1)
    V = pred.policy_evaluation(CLIFF, walker, 1.0)
    cells = [36, 24, 12, *range(12), 23, 35]
    settings = dict(discount_factor=1.0, max_steps=1000)
    mc = pred.prediction_errors(pred.mc_prediction, lambda: make_env("CliffWalking-v1"), walker, V, cells,
                                100, range(3), **settings)
    td = pred.prediction_errors(pred.td0_prediction, lambda: make_env("CliffWalking-v1"), walker, V, cells,
                                100, range(3), learning_rate=0.1, **settings)
    assert mc[:, -1].mean() < td[:, -1].mean() and mc[:, -1].mean() < mc[:, 9].mean()


def test_td_bootstraps_through_the_cap_and_mc_does_not():
    td = pred.td0_prediction(CLIFF, UP, 200, 0.1, 0.95, np.random.default_rng(0), 99)
    mc = pred.mc_prediction(CLIFF, UP, 200, 0.95, np.random.default_rng(0), 99)
    np.testing.assert_allclose(td[[36, 24, 12, 0]], -20, atol=1e-3)
    assert mc[36] == pytest.approx(-(1 - 0.95 ** 99) / 0.05) and mc[0] > -19.9


def test_snapshots_hold_one_copy_per_episode():
    snaps = []
    V = pred.td0_prediction(CLIFF, pred.cliff_walker(0.1), 4, 0.3, 0.9, np.random.default_rng(0), 50,
                            snapshots=snaps)
    assert len(snaps) == 4 and np.array_equal(snaps[-1], V) and snaps[0] is not snaps[1]
