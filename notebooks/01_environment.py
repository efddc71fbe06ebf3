# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/01_environment.ipynb)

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
# # Chapter 1 — The CliffWalking environment
#
# **In this chapter you will**
# - Make Gymnasium's `CliffWalking-v1` world and read its observation and action spaces.
# - Turn a state number into a grid position and back.
# - See what each step pays: -1 for a move, -100 for the cliff, and -1 for the step into the goal.
# - Tell `terminated` from `truncated`, and see why we cap episodes with `max_steps`.
# - Draw the world as a picture (`rgb_array`) and as text (`ansi`).
#
# Terms with a link on their first use are defined in the [glossary](glossary.ipynb).
#
# Training a real robot is slow, costly and cannot be undone; a simulated world lets us try
# an idea in seconds. Gymnasium gives every such world the same small API — `reset` and
# `step` — so the code we write here works on many of them.

# %%
import matplotlib.pyplot as plt

from qlearn_helpers import make_env, transition_table

# %% [markdown]
# `make_env` is `gym.make` with clearer errors (the article this course grew from, a W&B
# tutorial, used `CliffWalking-v0`; today it is `CliffWalking-v1`). Asking for `render_mode="rgb_array"` lets us take pictures of the
# world later.

# %%
# NBVAL_CHECK_OUTPUT
env = make_env("CliffWalking-v1", render_mode="rgb_array")
print("observations:", env.observation_space)
print("actions:     ", env.action_space)

# %% [markdown]
# ## States: one number per grid cell
#
# The world is a grid of 4 rows and 12 columns. A [*state*](glossary.ipynb#state) is the cell's number,
# `state = row * 12 + col`, so the start in the bottom-left corner, row 3 and column 0,
# is state 36, and the goal in the bottom-right corner is state 47.

# %%
# NBVAL_CHECK_OUTPUT
n_rows, n_cols = 4, 12


def to_state(row, col):
    return row * n_cols + col


def to_position(state):
    return divmod(state, n_cols)


print("start:", to_state(3, 0), " goal:", to_state(3, 11), " state 25 is at", to_position(25))

# %% [markdown]
# Of the 48 cells, the [*agent*](glossary.ipynb#agent) (the learner that moves through the
# world) can only ever *stand* on 37: the 36 cells of the top three rows
# and the start. The ten cliff cells send it straight back to the start, and reaching the goal
# ends the episode. We can check that by following every move from the start through the
# [*environment*](glossary.ipynb#environment)'s own [*model*](glossary.ipynb#model) of itself, `env.unwrapped.P` (read into arrays by `transition_table`).

# %%
# NBVAL_CHECK_OUTPUT
model = transition_table(env)
standing, frontier = {36}, [36]
while frontier:
    state = frontier.pop()
    for action in range(4):
        if not model.terminated[state, action, 0]:
            nxt = int(model.next_state[state, action, 0])
            if nxt not in standing:
                standing.add(nxt)
                frontier.append(nxt)
print(len(standing), "cells the agent can stand on")

# %% [markdown]
# ## Actions
#
# Four moves, numbered clockwise from up: the [*actions*](glossary.ipynb#action). Moving into a
# wall leaves the agent where it is, and still costs the step (the `reset` and `step` cell below shows
# it: *left* from the start, against the left wall, stays on 36).

# %%
ACTIONS = {0: "up", 1: "right", 2: "down", 3: "left"}
ACTIONS

# %% [markdown]
# ## `reset` and `step`
#
# An [*episode*](glossary.ipynb#episode) is one walk from the start until it ends. `reset`
# puts the agent on the start and returns `(state, info)`. `step(action)` returns five things:
# the new state, the [*reward*](glossary.ipynb#reward), `terminated`, `truncated` and an `info` dict.
#
# - [**terminated**](glossary.ipynb#terminated) — the episode ended *inside the world's rules*:
#   the agent reached the goal. There is no future after it, which matters for the update rule
#   in chapter 5.
# - [**truncated**](glossary.ipynb#truncated) — the episode was cut short from *outside*, by a
#   time limit. The world itself would have gone on, and chapter 5 learns from it that way.

# %%
# NBVAL_CHECK_OUTPUT
state, info = env.reset(seed=0)
print("reset ->", state, info)
print("left  ->", env.step(3))
print("up    ->", env.step(0))
print("right ->", env.step(1))

# %% [markdown]
# ## Rewards
#
# Every step costs **-1**, so shorter paths are better. Stepping into the cliff costs **-100**
# and sends the agent back to the start — the episode does *not* end there. Let's walk right
# from the start, straight into the cliff:

# %%
# NBVAL_CHECK_OUTPUT
env.reset(seed=0)
print("into the cliff ->", env.step(1))

# %% [markdown]
# The fastest safe route goes up, eleven times right, then down into the goal. The goal gives
# no prize: the step into it costs -1 like any other. So the route's 13 steps add up to
# **-13**, the best [*return*](glossary.ipynb#return) (total reward) an episode can have. That
# is the number our agent should reach in chapter 6.

# %%
# NBVAL_CHECK_OUTPUT
env.reset(seed=0)
route = [0] + [1] * 11 + [2]
total, terminated = 0, False
for action in route:
    state, reward, terminated, truncated, info = env.step(action)
    total += reward
print(f"last step: into state {state}, reward {reward}, terminated={terminated}")
print(f"{len(route)} steps, total reward {total}")

# %% [markdown]
# ## No time limit: why we need `max_steps`
#
# Many Gymnasium worlds come wrapped in a time limit; CliffWalking does not (its spec has no
# `max_episode_steps`). An agent that wanders, or a policy that walks into a wall forever,
# would never finish an episode. That is why training and evaluation cap every episode at
# `max_steps` (99 in the article). In training the cap is a time limit wrapped around the
# world, so the step it cuts reports `truncated=True` (chapter 5 shows it).

# %%
# NBVAL_CHECK_OUTPUT
print("built-in step limit:", env.spec.max_episode_steps)

# %% [markdown]
# ## Looking at the world
#
# With `render_mode="rgb_array"`, `render()` returns a picture as an array of pixels; with
# `"ansi"` it returns text: `x` is the agent, `C` the cliff, `T` the goal.

# %%
env.reset(seed=0)
frame = env.render()
print("frame shape:", frame.shape)
plt.figure(figsize=(9, 3))
plt.imshow(frame)
plt.title("CliffWalking-v1 after reset: the agent on the start (bottom left), the cliff, the goal flag")
plt.axis("off")
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
text_env = make_env("CliffWalking-v1", render_mode="ansi")
text_env.reset(seed=0)
print(text_env.render())

# %% [markdown]
# ## Recap
#
# - 48 states numbered `row * 12 + col`; the agent stands on 37 of them; start 36, goal 47.
# - 4 actions: 0 up, 1 right, 2 down, 3 left.
# - -1 per step (the step into the goal too), -100 and back to the start for the cliff; the best
#   episode scores -13.
# - `terminated` means the world ended the episode (goal); `truncated` means a time limit cut it.
# - CliffWalking has no time limit of its own, so we bring one: `max_steps`.
#
# ## Try this
#
# 1. Walk right along the top row: `env.reset(seed=0)`, then `env.step(0)` three times (up to
#    the top row, state 0) and `env.step(1)` a few times. Look for the state number growing by 1
#    per step right, and for the wall: one more `env.step(0)` from the top row leaves the state
#    as it is, at a cost of -1.
# 2. From the start, step right into the cliff twice in a row. Look for -100 each time and the
#    state staying 36: the episode never ends there.
# 3. Make the slippery cliff, `make_env("CliffWalkingSlippery-v1")`, and repeat one move from the
#    same state after `reset(seed=...)` with different seeds. Look for different next states.
#
# ## Check yourself
#
# Pick an answer: the quiz says at once whether it is right, and why.

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("01_environment")

# %% [markdown]
# <!-- answer key of quiz 01_environment: written from qlearn_helpers/grading/quizzes/01_environment.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. The agent stands on state 25. Where is it on the 4 x 12 grid?**
#
# - (a) Row 1, column 2.
# - (b) Row 2, column 5.
# - (c) Row 2, column 1.
#
# <details><summary>Answer</summary>
#
# **(c) Row 2, column 1.** 25 = 2 * 12 + 1, and state = row * 12 + col.
#
# - Not (a): That swaps row and column: row 1, column 2 is state 1 * 12 + 2 = 14.
# - Not (b): 25 divided by 12 is 2 with remainder 1, not 5: the column is the remainder.
#
# </details>
#
# **2. From the start the agent steps right, into the cliff. What does `step` return?**
#
# - (a) Reward -100, back on the start (state 36), `terminated=False`.
# - (b) Reward -100 and `terminated=True`.
# - (c) Reward -1 on state 37.
#
# <details><summary>Answer</summary>
#
# **(a) Reward -100, back on the start (state 36), `terminated=False`.** The cliff costs -100 and sends the agent back to the start; the episode goes on.
#
# - Not (b): In CliffWalking-v1 the cliff does not end the episode; only the goal does.
# - Not (c): State 37 is a cliff cell: the agent is never left standing there.
#
# </details>
#
# **3. An episode is cut after `max_steps` steps. Which flag is set?**
#
# - (a) `terminated`: the episode is over.
# - (b) Neither: CliffWalking has no time limit.
# - (c) `truncated`: the limit came from outside the world's rules.
#
# <details><summary>Answer</summary>
#
# **(c) `truncated`: the limit came from outside the world's rules.** The world itself would have gone on; a time limit stopped it.
#
# - Not (a): `terminated` means the world ended the episode, here only at the goal.
# - Not (b): It has none of its own, which is why we add `max_steps`: training wraps the world in a time limit of that many steps, and the step it cuts reports `truncated`.
#
# </details>
#
# **4. What does the last step of the best route, down into the goal, pay?**
#
# - (a) 0: reaching the goal is free.
# - (b) +100, a prize for the goal.
# - (c) -1, like every other step.
#
# <details><summary>Answer</summary>
#
# **(c) -1, like every other step.** The goal gives no bonus: the step into it costs -1, so the 13-step route totals -13.
#
# - Not (a): The printout shows reward -1 for the step into state 47.
# - Not (b): CliffWalking has no positive reward at all; shorter is better.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# This chapter has no exercise of its own. Before you go on, write down the state numbers of
# the route above (start 36, then 24, 25, …) and check them with `to_state`. The first
# exercise, [exercise 2 — the Q-table](../exercises/02_q_table.ipynb), comes with the next chapter.
#
# **Next:** [Chapter 2 — The Q-table](02_q_table.ipynb), a table that stores how good each move
# is in each state.
