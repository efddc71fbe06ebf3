"""Right answers to the exercises, written as a learner would; none of them imports qlearn_helpers.

The checkers refuse the package's own functions handed in, so the tests that a right answer
passes use these.
"""

import math

import numpy as np


def initialize_q_table(state_space, action_space):
    return np.zeros((state_space, action_space))


def epsilon_greedy(Qtable, state, epsilon, rng):
    if rng.random() < epsilon:
        return int(rng.integers(Qtable.shape[1]))
    return int(np.argmax(Qtable[state]))


def decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate):
    return min_epsilon + (max_epsilon - min_epsilon) * math.exp(-decay_rate * episode)


def q_learning_update(Qtable, state, action, reward, new_state, terminated, learning_rate,
                      discount_factor):
    future = 0.0 if terminated else np.max(Qtable[new_state])
    td_error = reward + discount_factor * future - Qtable[state, action]
    Qtable[state, action] += learning_rate * td_error
    return td_error


def sarsa_update(Qtable, state, action, reward, new_state, new_action, terminated, learning_rate,
                 discount_factor):
    future = 0.0 if terminated else Qtable[new_state, new_action]
    td_error = reward + discount_factor * future - Qtable[state, action]
    Qtable[state, action] += learning_rate * td_error
    return td_error


def double_q_learning_update(Qtable_a, Qtable_b, state, action, reward, new_state, terminated,
                             learning_rate, discount_factor):
    future = 0.0 if terminated else Qtable_b[new_state, np.argmax(Qtable_a[new_state])]
    td_error = reward + discount_factor * future - Qtable_a[state, action]
    Qtable_a[state, action] += learning_rate * td_error
    return td_error


def evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed):
    totals = []
    for episode in range(n_eval_episodes):
        state, info = env.reset(seed=seed[episode]) if seed else env.reset()
        total = 0.0
        for _ in range(max_steps):
            state, reward, terminated, truncated, info = env.step(int(np.argmax(Qtable[state])))
            total += reward
            if terminated or truncated:
                break
        totals.append(total)
    return float(np.mean(totals)), float(np.std(totals))
