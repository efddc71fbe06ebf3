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
# are noisy, the max picks the one that happens to be too high. So the target is biased upwards:
# [maximization bias](../notebooks/glossary.ipynb#maximization-bias) (Sutton & Barto, 2nd ed.,
# 2018, section 6.7). Double Q-learning keeps two tables. Table A **picks** the best next
# action; table B **says what it is worth**:
#
# $$Q_A(s, a) \leftarrow Q_A(s, a) + \alpha\,\big(r + \gamma\, Q_B\big(s', \arg\max_{a'} Q_A(s', a')\big) - Q_A(s, a)\big)$$
#
# with the future term dropped when `terminated`. Write
# `double_q_learning_update(Qtable_a, Qtable_b, state, action, reward, new_state, terminated,
# learning_rate, discount_factor)`. It changes `Qtable_a[state, action]` **in place**, and
# nothing else. It **returns the TD error**. Break ties towards the lowest action, as
# `np.argmax` and the package do. You do not swap the tables yourself: the training loop flips
# a fair coin at every step to decide which table plays A.

# %%
import numpy as np

from qlearn_helpers import Config, make_env, train
from qlearn_helpers.grading import check_double_q_learning_update, require_checked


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


# %% tags=["nbval-check-output"]
check_double_q_learning_update(double_q_learning_update)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_double_q_learning_update(double_q_learning_update, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# ## Your rule against maximization bias
#
# The book's world (Example 6.7) is `MaximizationBias-v0`. From A, *right* ends the episode with
# reward 0. *Left* leads to B, whose 10 actions all end it with a reward drawn around −0.1. Left
# is worse on average. So an agent that knew the true values would go left only when exploring.
#
# Below are 100 runs of 300 episodes each, with Q-learning and with Double Q-learning **using
# your function** (`update=`). The settings are the book's: epsilon 0.1, step size 0.1, no
# discount. An episode of 2 steps went left.
#
# One difference from chapter 10: `train` explores among all 10 of the world's actions, also in
# A, where actions 1 to 9 all do what *right* does. So a random move goes left only 1 time in
# 10, and exploring alone goes left 0.1 × 0.1 = **1 %** of the time, not 5 %. Ties go to the
# lowest action, left, so both algorithms start out going left.

# %% tags=["nbval-check-output"]
require_checked(double_q_learning_update)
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
# Q-learning still goes left in 6.0 % of the last 100 episodes, six times the 1 % that
# exploring explains. The max over B's ten noisy estimates makes left look better than it is.
# Your Double Q-learning goes left in 1.2 %, close to the 1 %. The action that one table finds
# luckiest is valued by the other table, whose estimate of it is not lucky in the same way.

# %% [markdown]
# ## Why? A question in the style of Sutton & Barto
#
# Suppose that at some step both tables hold exactly the same numbers, $Q_A = Q_B$. What target
# does your update compute then? And what does that tell you about why the coin gives each
# sample to **one** table only, never to both?
#
# <details><summary>A model answer (try it yourself first)</summary>
#
# With $Q_A = Q_B$, B's value of A's pick is A's own best value:
#
# $$Q_Big(s', rg\max_{a'} Q_A(s', a')ig) = Q_Aig(s', rg\max_{a'} Q_A(s', a')ig) = \max_{a'} Q_A(s', a').$$
#
# That is Q-learning's target, with its maximization bias: the table that picks also values.
# So Double Q-learning helps only while the two tables differ. They differ because each sample
# updates just one of them, so each table's noise is its own. If every sample updated both
# tables, two tables that start equal would get the same targets and stay equal forever. That
# would be Q-learning, bias included. Both tables start at 0, so the first targets are
# Q-learning's; the tables come apart as the coin hands them different rewards.
#
# You can check the first part on your function. Make a random table,
# `q = np.random.default_rng(0).normal(size=(3, 4))`, and compare
# `double_q_learning_update(q.copy(), q.copy(), 0, 1, 0.0, 2, False, 1.0, 1.0)` with
# `q_learning_update(q.copy(), 0, 1, 0.0, 2, False, 1.0, 1.0)` from `qlearn_helpers.tabular`.
# Both return the same TD error, 0.1734.
#
# </details>
