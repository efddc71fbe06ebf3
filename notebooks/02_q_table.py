# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/02_q_table.ipynb)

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
# # Chapter 2 — The Q-table
#
# **In this chapter you will**
# - Learn what a Q-value is and why a table can hold all of them here.
# - Create the table with `initialize_q_table`.
# - Read one row and pick the best action from it.
# - Compare a learned value with the exact one, and see why it is not there yet.
# - Draw a table over the 4 × 12 grid, and see why a fresh one has no arrows.

# %%
import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import Config, initialize_q_table, make_env, train
from qlearn_helpers.course.oracle import value_iteration
from qlearn_helpers.course.plots import plot_q_table

# %% [markdown]
# ## One number per state and action
#
# $Q(s, a)$, the [*Q-value*](glossary.ipynb#q-value), is the agent's estimate of the total
# [*discounted*](glossary.ipynb#discount) reward it will collect if it takes action $a$ in state
# $s$ and plays as well as it can afterwards. Discounted means that a reward counts less the
# further ahead it lies: one $k$ steps ahead is multiplied by $\gamma^k$, with the discount
# $\gamma = 0.95$ here. With 48 states and 4 actions there are only 192 such numbers,
# so we keep them all in a [*Q-table*](glossary.ipynb#q-table): **one row per state, one column
# per action**.
#
# Before any experience the agent knows nothing, and every entry starts at zero.

# %%
# NBVAL_CHECK_OUTPUT
env = make_env("CliffWalking-v1")
state_space = env.observation_space.n
action_space = env.action_space.n
Qtable = initialize_q_table(state_space, action_space)
print(Qtable.shape)

# %% [markdown]
# ## Reading a row
#
# The row of a state lists the value of each of its four actions. Acting
# [*greedily*](glossary.ipynb#greedy) means taking the column with the largest value. In a fresh
# table all four are zero, a four-way tie, and `np.argmax` returns the first one (up). How ties
# are broken matters more than it seems: chapter 3 shows why.

# %%
# NBVAL_CHECK_OUTPUT
print("row of the start state:", Qtable[36], "-> greedy action", int(np.argmax(Qtable[36])))

# %% [markdown]
# To see what a learned table looks like, let's train for 300 episodes with the helper that
# chapter 5 builds (don't worry about how yet) and read the same row.

# %%
# NBVAL_CHECK_OUTPUT
result = train(env, Config(n_training_episodes=300), progress=False)
learned = result.Qtable
np.set_printoptions(precision=2, suppress=True)
print("start row after training [up, right, down, left]:", learned[36])
# Without a fall an episode pays at least 99 x -1 = -99, so a return of -100 or less means a fall.
print("training episodes with a fall into the cliff:", int((result.episode_returns <= -100).sum()), "of 300")

# %% [markdown]
# *Right*, into the cliff, is worth about -109: -100 for the fall and the walk that is still
# ahead. *Up* is the best of the four, so the row already tells the agent what to do: taking
# each row's best action is the table's greedy [*policy*](glossary.ipynb#policy).
#
# How close is -9.24 to the truth? The exact value of *up* is the 13-step path with each later
# reward discounted by 0.95: $-(1 + 0.95 + \dots + 0.95^{12}) \approx -9.73$. Value iteration
# (chapter 5) computes it from the world's model:

# %%
# NBVAL_CHECK_OUTPUT
Q_star, _ = value_iteration(env, Config().discount_factor)
print(f"exact Q*(36, up) = {Q_star[36, 0]:.2f}, learned after 300 episodes: {learned[36, 0]:.2f}")

# %% [markdown]
# The learned value is *above* the exact one. It is not converged yet: values start at 0, above
# every true value here, and come down towards $Q^*$ as the agent learns. With more episodes
# it gets there (Try this 3 below; chapter 7 watches it happen).
#
# ## The table on the grid
#
# Each state is a cell, so we can draw the table over the grid: the colour is the best value
# of the cell, $\max_a Q(s, a)$, and the arrow is the greedy action. The bottom row is grey
# except for the start: the cliff cells and the goal (G). The agent *does* step into the cliff:
# it fell in every one of the 300 training episodes above, because it still explores a lot
# (chapter 3). But each fall sends it straight back to the start, so it never stands on a cliff
# cell. Their rows are never updated and stay zero:

# %%
# NBVAL_CHECK_OUTPUT
print("cliff rows (states 37-46) all zero after training:", not learned[37:47].any())

# %% [markdown]
# The fresh table gets no arrows at all: in every cell the four values are tied, so no action
# is preferred yet, and the plot says so.

# %%
fig, axes = plt.subplots(2, 1, figsize=(9, 6), layout="constrained")
plot_q_table(Qtable, env, ax=axes[0], title="a fresh table: all zeros")
plot_q_table(learned, env, ax=axes[1], title="after 300 episodes of Q-learning")
plt.show()

# %% [markdown]
# ## Recap
#
# - The Q-table has shape (states, actions) = (48, 4) and starts at zero.
# - `Qtable[state]` is a row of four action values; `np.argmax` of it is the greedy action.
# - After 300 episodes the values are close to the exact ones, but not there yet.
#
# ## Try this
#
# 1. Train for 50 episodes instead of 300 and print the start row. Look for *up* at about -6.5:
#    even further above the exact -9.73, because fewer updates have pulled it down from 0.
# 2. Print `learned[24]`, the cell above the start. Look for *right* as its best action (about
#    -8.7) and *down*, back to the start, worse (about -9.8).
# 3. Train again with `Config(n_training_episodes=3_000)` and print the new table's `[36, 0]`.
#    Look for it coming down to -9.73, the exact value.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("02_q_table")

# %% [markdown]
# <!-- answer key of quiz 02_q_table: written from qlearn_helpers/grading/quizzes/02_q_table.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. What does Q(s, a) estimate?**
#
# - (a) The total discounted reward from taking a in s and acting well afterwards.
# - (b) The reward of the next step only.
# - (c) The probability that a is the best action.
#
# <details><summary>Answer</summary>
#
# **(a) The total discounted reward from taking a in s and acting well afterwards.** It looks ahead over the rest of the episode, not only at the next reward.
#
# - Not (b): That is r; Q also counts every reward after it, discounted.
# - Not (c): Q is a value in reward units, not a probability.
#
# </details>
#
# **2. Why does a table work here and not for a robot's camera images?**
#
# - (a) CliffWalking has only 48 states x 4 actions = 192 numbers to store.
# - (b) Tables only work when rewards are negative.
# - (c) Images have no actions.
#
# <details><summary>Answer</summary>
#
# **(a) CliffWalking has only 48 states x 4 actions = 192 numbers to store.** A table needs one entry per state and action; images have far too many states.
#
# - Not (b): Tables do not care about the sign of rewards.
# - Not (c): The trouble is the number of states, not the actions.
#
# </details>
#
# **3. After 300 episodes Q(36, up) is about -9.24, while the exact optimum is -9.73. Why higher?**
#
# - (a) Training has not converged yet, and the table started at 0, above every true value.
# - (b) Q-learning overestimates on purpose.
# - (c) The optimum is wrong: the best path scores -13.
#
# <details><summary>Answer</summary>
#
# **(a) Training has not converged yet, and the table started at 0, above every true value.** Values come down from 0 towards Q*; after 300 episodes this one has not got all the way.
#
# - Not (b): It does not: with more training this value reaches -9.73.
# - Not (c): -13 is the undiscounted total; -9.73 is the same path discounted by 0.95 a step.
#
# </details>
#
# **4. Why has the fresh table's plot no arrows?**
#
# - (a) The agent cannot move yet.
# - (b) In every cell all four values are equal, so no action is preferred.
# - (c) Arrows are only drawn after 100 episodes.
#
# <details><summary>Answer</summary>
#
# **(b) In every cell all four values are equal, so no action is preferred.** np.argmax would pick 'up', the first of four ties, but nothing has been learned.
#
# - Not (a): It can move; the table just has no preference yet.
# - Not (c): The plot draws an arrow wherever one action stands out.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 2 — the Q-table](../exercises/02_q_table.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/02_q_table.ipynb))
# and write `initialize_q_table` yourself; its checker tells you what to fix. A worked version
# is in `solutions/`, for afterwards.
#
# **Next:** [Chapter 3 — Epsilon-greedy and its decay](03_epsilon_greedy.ipynb): how the agent
# chooses between trying something new and using what it knows.
