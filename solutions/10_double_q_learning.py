# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/10_double_q_learning.ipynb)

# %%
# Set-up. In Google Colab this installs the course's helpers; Colab's own gymnasium, pygame and
# ipywidgets 7 stay as they are (no restart needed). Elsewhere it does nothing.
import sys

if "google.colab" in sys.modules:
    import subprocess

    print("Installing the course's helpers (qlearn-course) from GitHub...", end=" ", flush=True)
    subprocess.run([sys.executable, "-m", "pip", "install", "--quiet",
                    "qlearn-course @ git+https://github.com/qlearn-course/qlearn-course@main"], check=True)
    print("done.")

# %% [markdown]
# # Exercise 10 — The Double Q-learning update
#
# Q-learning's target takes the **max** over the next state's estimates. When those estimates
# are noisy, the max picks the one that happens to be too high, so the target is biased upwards
# (maximization bias, Sutton & Barto, 2nd ed., 2018, section 6.7). Double Q-learning keeps two
# tables: table A **chooses** the best next action, table B **says what it is worth**:
#
# $$Q_A(s, a) \leftarrow Q_A(s, a) + \alpha\,\big(r + \gamma\, Q_B\big(s', \arg\max_{a'} Q_A(s', a')\big) - Q_A(s, a)\big)$$
#
# with the future term dropped when `terminated`. Write
# `double_q_learning_update(Qtable_a, Qtable_b, state, action, reward, new_state, terminated,
# learning_rate, discount_factor)`: change `Qtable_a[state, action]` **in place** (and nothing
# else) and **return the TD error**. `np.argmax` breaks ties towards the lowest action, as the
# package does. You do not swap the tables yourself: the training loop flips a fair coin at
# every step to decide which table plays A.

# %%
import numpy as np

from qlearn_helpers import Config, make_env, train
from qlearn_helpers.grading import check_double_q_learning_update


# %%
def double_q_learning_update(Qtable_a, Qtable_b, state, action, reward, new_state, terminated,
                             learning_rate, discount_factor):
    """Move Qtable_a[state, action] towards B's value of A's best next action; return the TD error."""
    ### BEGIN SOLUTION
    best_next = np.argmax(Qtable_a[new_state])
    future = 0.0 if terminated else Qtable_b[new_state, best_next]
    td_error = reward + discount_factor * future - Qtable_a[state, action]
    Qtable_a[state, action] += learning_rate * td_error
    return td_error
    ### END SOLUTION


# %%
check_double_q_learning_update(double_q_learning_update)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_double_q_learning_update(double_q_learning_update, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# ## Your rule against maximization bias
#
# The book's world (Example 6.7), `MaximizationBias-v0`: from A, *right* ends the episode with
# reward 0; *left* leads to B, whose 10 actions all end it with a reward drawn around −0.1. Left
# is worse on average, so an agent that knew the true values would go left only when exploring:
# with epsilon 0.1 and two actions in A, 5 % of the time.
#
# Below, 100 runs of 300 episodes each (epsilon 0.1, step size 0.1, no discount, as in the
# book), with Q-learning and with Double Q-learning **using your function** (`update=`). An
# episode of 2 steps went left. Ties go to the lowest action here, and left is action 0, so both
# start out going left; chapter 10 draws the book's Figure 6.5, with random ties.

# %%
# NBVAL_CHECK_OUTPUT
env = make_env("MaximizationBias-v0")
config = Config(env_id="MaximizationBias-v0", n_training_episodes=300, learning_rate=0.1,
                discount_factor=1.0, min_epsilon=0.1, max_epsilon=0.1, decay_rate=0.0, max_steps=2)
for name, algorithm, update in [("Q-learning", "q_learning", None),
                                ("Double Q-learning, your rule", "double_q_learning",
                                 double_q_learning_update)]:
    left = np.array([train(env, config.replace(seed=run), progress=False, algorithm=algorithm,
                           update=update).episode_lengths == 2 for run in range(100)])
    print(f"{name}: left in {left[:, -100:].mean():.1%} of the last 100 episodes")

# %% [markdown]
# Q-learning still goes left far more often than the 5 % exploration explains (about 14 % of
# the last 100 episodes): the max over B's ten noisy estimates makes left look better than it
# is. Your Double Q-learning goes left less often, about 8 %, closer to the 5 %: the action one
# table finds luckiest is valued by the other table, whose estimate of that action is not lucky
# in the same way.
