# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/03_epsilon_greedy.ipynb)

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
# # Exercise 3 — Epsilon-greedy and its decay
#
# Two functions to write. Replace each `raise NotImplementedError`, run the cell, then its check.
#
# ## 3a. `epsilon_greedy(Qtable, state, epsilon, rng)`
#
# With probability `epsilon` return a uniformly random action, otherwise the greedy one,
# `np.argmax(Qtable[state])`. Draw every random number from `rng` (a
# `numpy.random.Generator`): `rng.random() < epsilon` for the coin flip and
# `rng.integers(n_actions)` for the random action, where `n_actions = Qtable.shape[1]` (the
# checker's tables have 3 to 6 actions, not always 4). Every action can come up when
# exploring, the greedy one too.

# %%
import math

import numpy as np

from qlearn_helpers.grading import check_decay_epsilon, check_epsilon_greedy, require_checked


# %%
def epsilon_greedy(Qtable, state, epsilon, rng):
    """A random action with probability epsilon, else the best action of Qtable[state]."""
    ### BEGIN SOLUTION
    if rng.random() < epsilon:
        return int(rng.integers(Qtable.shape[1]))
    return int(np.argmax(Qtable[state]))
    ### END SOLUTION


# %% tags=["nbval-check-output"]
check_epsilon_greedy(epsilon_greedy)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_epsilon_greedy(epsilon_greedy, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# ## 3b. `decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)`
#
# $$\varepsilon = \varepsilon_{\min} + (\varepsilon_{\max} - \varepsilon_{\min})\, e^{-\text{decay\_rate} \cdot \text{episode}}$$

# %%
def decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate):
    """Epsilon for this episode, decaying exponentially from max_epsilon to min_epsilon."""
    ### BEGIN SOLUTION
    return min_epsilon + (max_epsilon - min_epsilon) * math.exp(-decay_rate * episode)
    ### END SOLUTION


# %% tags=["nbval-check-output"]
check_decay_epsilon(decay_epsilon)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_decay_epsilon(decay_epsilon, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# With both passing: the article's schedule at a few episodes.

# %% tags=["nbval-check-output"]
require_checked(epsilon_greedy, decay_epsilon)
print([round(decay_epsilon(e, 0.05, 1.0, 0.0005), 3) for e in (0, 1000, 5000)])

# %% [markdown]
# ## Why? (a question to answer in words)
#
# Keep epsilon at 1 throughout training: every action is random, and the agent never follows
# its own table. Does Q-learning still learn the best path? Think about what its target looks
# at (chapter 5 writes it out). Write your answer, then open the model answer.
#
# <details><summary>Model answer</summary>
#
# Yes, given enough episodes. Q-learning's target takes the *best* next value, whatever the
# agent really does next. So what it learns does not depend on how it acts, only on which
# moves it tries, and how often. Random actions try them all. This is what *off-policy* means
# (chapter 7). The cost is time: random episodes are long and fall often, so training reward
# stays poor throughout. The cell below trains with epsilon 1 for 500 and 2,000 episodes.
#
# </details>

# %% tags=["nbval-check-output"]
from qlearn_helpers import Config, evaluate_agent, make_env, train

cliff = make_env("CliffWalking-v1")
for n in (500, 2_000):
    result = train(cliff, Config(n_training_episodes=n, max_epsilon=1.0, min_epsilon=1.0), progress=False)
    print(f"epsilon 1 for {n:5,} episodes: mean training reward {result.episode_returns.mean():8.1f}, "
          f"greedy evaluation {evaluate_agent(cliff, 99, 1, result.Qtable, ())[0]}")
