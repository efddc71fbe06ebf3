# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/03_epsilon_greedy.ipynb)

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

from qlearn_helpers.grading import check_decay_epsilon, check_epsilon_greedy


# %%
def epsilon_greedy(Qtable, state, epsilon, rng):
    """A random action with probability epsilon, else the best action of Qtable[state]."""
    # YOUR CODE HERE
    raise NotImplementedError()


# %%
check_epsilon_greedy(epsilon_greedy)


# %% [markdown]
# ## 3b. `decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate)`
#
# $$\varepsilon = \varepsilon_{\min} + (\varepsilon_{\max} - \varepsilon_{\min})\, e^{-\text{decay\_rate} \cdot \text{episode}}$$

# %%
def decay_epsilon(episode, min_epsilon, max_epsilon, decay_rate):
    """Epsilon for this episode, decaying exponentially from max_epsilon to min_epsilon."""
    # YOUR CODE HERE
    raise NotImplementedError()


# %%
check_decay_epsilon(decay_epsilon)

# %% [markdown]
# With both passing: the article's schedule at a few episodes.

# %%
# NBVAL_CHECK_OUTPUT
print([round(decay_epsilon(e, 0.05, 1.0, 0.0005), 3) for e in (0, 1000, 5000)])
