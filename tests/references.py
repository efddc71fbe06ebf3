"""From-scratch references the tests compare the package with; none of them imports qlearn_helpers."""

import random

import gymnasium as gym
import numpy as np


def coins(seed, run=0):
    """Double Q-learning's coin flips for a run, as the package documents them: True when a
    uniform draw of numpy's default_rng([seed, run, 1]) falls below 0.5."""
    generator = np.random.default_rng([seed, run, 1])
    while True:
        yield generator.random() < 0.5


def tabular_control(config, algorithm):
    """Q-learning or Double Q-learning on CliffWalking's own model, drawing randomness as train() does.

    Returns the greedy policy's table (Double Q: the mean of the two) and the episode returns.
    """
    model = gym.make("CliffWalking-v1").unwrapped.P
    qa = [[config.initial_value] * 4 for _ in range(48)]
    qb = [row[:] for row in qa]
    rng = np.random.default_rng(config.seed)
    flips = coins(config.seed)
    double = algorithm == "double_q_learning"

    def choose(state, eps):
        if rng.random() < eps:
            return int(rng.integers(4))
        values = [a + b for a, b in zip(qa[state], qb[state], strict=True)] if double else qa[state]
        return values.index(max(values))

    returns = []
    for episode in range(config.n_training_episodes):
        eps = config.min_epsilon + (config.max_epsilon - config.min_epsilon) * np.exp(
            -config.decay_rate * episode)
        state, total = 36, 0.0
        action = choose(state, eps)
        for _ in range(config.max_steps):
            _, new_state, reward, done = model[state][action][0]
            if double:  # heads: table B learns, A values its choice
                learner, valuer = (qb, qa) if next(flips) else (qa, qb)
                best = learner[new_state].index(max(learner[new_state]))
                future = valuer[new_state][best]
            else:
                learner, future = qa, max(qa[new_state])
            target = reward if done else reward + config.discount_factor * future
            learner[state][action] += config.learning_rate * (target - learner[state][action])
            total += reward
            action, state = choose(new_state, eps), new_state
            if done:
                break
        returns.append(total)
    q = (np.array(qa) + np.array(qb)) / 2 if double else np.array(qa)
    return q, np.array(returns)


def maximization_bias_lefts(n_runs, algorithm, seed, episodes=300, n_b=10):
    """Figure 6.5 simulated directly with the book's settings and random tie-breaking.

    Returns runs x episodes, 1 where the episode went left from A.
    """
    rng = random.Random(seed)
    double = algorithm == "double_q_learning"
    lefts = np.zeros((n_runs, episodes))
    for run in range(n_runs):
        q1 = {"A": [0.0, 0.0], "B": [0.0] * n_b}
        q2 = {"A": [0.0, 0.0], "B": [0.0] * n_b}

        for episode in range(episodes):
            state = "A"
            while state is not None:
                values = [a + b for a, b in zip(q1[state], q2[state], strict=True)] if double else q1[state]
                if rng.random() < 0.1:
                    action = rng.randrange(len(values))
                else:
                    action = rng.choice([a for a, v in enumerate(values) if v == max(values)])
                if state == "A":
                    lefts[run, episode] = action == 0
                    reward, new_state = 0.0, ("B" if action == 0 else None)
                else:
                    reward, new_state = rng.gauss(-0.1, 1.0), None
                learner, valuer = (q2, q1) if double and rng.random() < 0.5 else (q1, q2)
                if new_state is None:
                    future = 0.0
                elif double:
                    row = learner[new_state]
                    future = valuer[new_state][row.index(max(row))]
                else:
                    future = max(learner[new_state])
                learner[state][action] += 0.1 * (reward + future - learner[state][action])
                state = new_state
    return lefts
