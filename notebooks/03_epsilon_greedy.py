# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/03_epsilon_greedy.ipynb)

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
# # Chapter 3 — Epsilon-greedy and its decay
#
# **In this chapter you will**
# - See when an agent that only exploits what it knows gets stuck, and when it explores by itself.
# - See how the table's starting values decide that: optimistic, zero and pessimistic starts.
# - Learn how ties between equal values are broken, and why it matters.
# - Choose actions epsilon-greedily with `epsilon_greedy`, and count how often each action comes up.
# - Follow epsilon down the article's exponential decay, and change it with sliders.

# %%
import inspect

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import (
    Config,
    decay_epsilon,
    epsilon_greedy,
    evaluate_agent,
    initialize_q_table,
    make_env,
    train,
)
from qlearn_helpers.course.oracle import greedy_return, value_iteration
from qlearn_helpers.worlds import WORLDS

# %% [markdown]
# ## Exploration vs exploitation
#
# An agent can **exploit** — take the best action it knows — or
# [**explore**](glossary.ipynb#exploration) — try something else to learn more. An agent that only
# exploits acts [*greedily*](glossary.ipynb#greedy). Does it get stuck? On the cliff, surprisingly,
# it does not. Here is a greedy learner: epsilon, the chance of a random move, is 0 throughout.

# %%
# NBVAL_CHECK_OUTPUT
cliff = make_env("CliffWalking-v1")
greedy = Config(n_training_episodes=50, max_epsilon=0, min_epsilon=0)
result = train(cliff, greedy, progress=False)
print("lengths of the first 8 episodes:", result.episode_lengths[:8])
print("lengths of the last 8 episodes: ", result.episode_lengths[-8:])
print("greedy evaluation after 50 episodes:", evaluate_agent(cliff, greedy.max_steps, 1, result.Qtable, ()))

# %% [markdown]
# It finds the best path, -13, without a single random move. The reason is the table's
# starting value. Every step here costs at least -1, so every true value is negative, and a
# table of zeros is **optimistic**: it expects more than the world gives. Each move the agent
# tries drops below 0; the moves it has not tried still say 0 and look better. So the greedy
# choice keeps moving on to untried moves. The first episodes are long (most hit the 99-step
# cap) while it tries them; they get shorter as it learns, and the last ones mostly take the
# 13-step path.
#
# FrozenLake (not slippery) is different. It is a 4 × 4 frozen lake: the agent starts in the
# top-left corner and must walk to the goal in the bottom-right corner; stepping into one of
# its holes ends the episode. Its only reward is +1 at the goal; every other step pays 0. A
# greedy learner there never finds the goal:

# %%
# NBVAL_CHECK_OUTPUT
world = WORLDS["FrozenLake, not slippery"]
lake = make_env(world.env_id, **world.env_kwargs)
greedy_lake = world.config.replace(n_training_episodes=200, max_epsilon=0.0, min_epsilon=0.0)
result = train(lake, greedy_lake, progress=False)
print("episodes that reached the goal:", int((result.episode_returns > 0).sum()), "of 200")
print("largest |value| in the table:", np.abs(result.Qtable).max())
print("episode lengths:", set(result.episode_lengths.tolist()))

# %% [markdown]
# Every reward it meets is 0, so every target is 0 and every value stays 0. Nothing ever makes
# one action look better than another. Each choice is a four-way tie, which `argmax` breaks
# towards action 0, *left*: the agent pushes the wall at the start for all 100 steps of every
# episode. With exploration (the world's tuned settings, here the article's own: epsilon starts
# at 1 and decays) it does find the goal, and its greedy policy then reaches it every time:

# %%
# NBVAL_CHECK_OUTPUT
result = train(lake, world.config, progress=False)
print("episodes that reached the goal:", int((result.episode_returns > 0).sum()), "of",
      world.config.n_training_episodes)
print("greedy policy reaches the goal with probability", greedy_return(lake, result.Qtable, 100))

# %% [markdown]
# > **Theory: [optimistic initial values](glossary.ipynb#optimistic-initial-values)** (Sutton & Barto, 2018, §2.6)
# >
# > Start every cell at the same value $Q_0(s, a) = q_0$. If $q_0$ is above every true value
# > $Q^*(s, a)$, each update pulls a tried action *down* below its untried neighbours:
# > $Q(s, a) \leftarrow Q(s, a) + \alpha\,(\text{target} - Q(s, a))$ with target $< q_0$.
# >
# > *Intuition:* a table that expects too much is disappointed by every move it tries, so it
# > tries the others. A start below the true values does the opposite: every tried move looks
# > better than the untried ones, and the agent repeats itself.
# >
# > `Config(initial_value=...)` sets $q_0$ (the article's is 0). On the lake no true value is
# > above 1, the goal's reward, so a start of 1.0 is optimistic and the greedy learner finds the
# > goal. On the cliff a start of -100 is pessimistic: it is below the true value of every move
# > except a fall into the cliff (about -109), and the greedy learner fails there too:

# %%
# NBVAL_CHECK_OUTPUT
result = train(lake, greedy_lake.replace(initial_value=1.0), progress=False)
print(f"lake, greedy, start 1.0:    goal in {int((result.episode_returns > 0).sum())} of 200 episodes, "
      f"greedy policy reaches it with probability {greedy_return(lake, result.Qtable, 100)}")
result = train(cliff, greedy.replace(initial_value=-100.0), progress=False)
print(f"cliff, greedy, start -100:  greedy evaluation {evaluate_agent(cliff, 99, 1, result.Qtable, ())[0]}, "
      f"greedy action 'up' in {int((result.Qtable.argmax(axis=1) == 0).sum())} of 48 cells")

# %% [markdown]
# With the pessimistic start the first move, *up*, gets a target of
# $-1 + 0.95 \times (-100) = -96$, better than the -100 of the untried moves. So the agent keeps
# going up, reaches the top-left corner and pushes the wall until the episode is cut at 99
# steps. It never learns that there is a goal.
#
# > **Theory: how [ties are broken](glossary.ipynb#tie-breaking)** (Sutton & Barto, 2018, §2.4)
# >
# > The greedy action is $\arg\max_a Q(s, a)$. When several actions share the largest value,
# > `np.argmax` (and this course's `greedy_action`) takes the **lowest** of them:
# > $\min\{a : Q(s, a) = \max_b Q(s, b)\}$. The book's bandit algorithm breaks ties at random
# > instead.
# >
# > *Intuition:* on a fresh table every cell is a tie, so the tie rule alone decides the first
# > greedy moves. Even the exact optimum has ties on the cliff, where two moves are equally good:

# %%
# NBVAL_CHECK_OUTPUT
Q_star, _ = value_iteration(cliff, 0.95)
tied = [s for s in range(36) if np.isclose(Q_star[s], Q_star[s].max()).sum() > 1]
print(f"{len(tied)} of the 36 cells of the top three rows have two or more best actions in Q*")
print("top-left corner, state 0, [up, right, down, left]:", np.round(Q_star[0], 2))

# %% [markdown]
# At the top-left corner *right* and *down* are both best: either way the goal is the same
# number of steps away. `argmax` takes *right*; every optimal path is 13 steps, so it does not
# change the score here. On the lake it decides everything: breaking ties at random, a greedy
# learner on the zero table wanders instead of pushing the wall, and finds the goal. (This small
# loop is only for the comparison; the package always breaks ties towards the lowest action.)

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(0)
Qtable, reached = initialize_q_table(16, 4), 0
for episode in range(200):
    state, _ = lake.reset(seed=0 if episode == 0 else None)
    for step in range(100):
        ties = np.flatnonzero(Qtable[state] == Qtable[state].max())
        action = int(rng.choice(ties))  # greedy, ties broken at random
        new_state, reward, terminated, truncated, _ = lake.step(action)
        future = 0.0 if terminated else Qtable[new_state].max()
        Qtable[state, action] += 0.7 * (reward + 0.95 * future - Qtable[state, action])
        state, reached = new_state, reached + (reward > 0)
        if terminated:
            break
print("random tie-breaking, epsilon 0: goal reached in", int(reached), "of 200 episodes")

# %% [markdown]
# So whether a greedy learner finds the lake's goal depends on two choices: the starting values
# and the tie rule. From a zero table, with ties always broken towards the same action, it never
# does; an optimistic start or random tie-breaking is enough. Epsilon-greedy exploration does
# not depend on either choice.
#
# ## Epsilon-greedy
#
# [*Epsilon-greedy*](glossary.ipynb#epsilon-greedy) explores on purpose: with probability
# $\varepsilon$ it takes a uniformly random action, otherwise the greedy one. The random branch
# gives each of the 4 actions probability $\varepsilon / 4$, the greedy action included. So the
# greedy action comes up with probability $1 - \varepsilon + \varepsilon / 4$ and each other
# action with $\varepsilon / 4$. Here is the package's `epsilon_greedy`, the function exercise 3
# asks you to write. Its first two checks only turn bad input into clear errors, and
# `greedy_action` is `int(np.argmax(Qtable[state]))`:

# %%
print(inspect.getsource(epsilon_greedy))

# %% [markdown]
# We check the probabilities by counting 10,000 choices:

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(0)
Qtable = initialize_q_table(48, 4)
Qtable[36] = [-1.0, -100.0, -5.0, -5.0]  # pretend the agent already learned a little

for epsilon in (0.0, 0.5, 1.0):
    actions = [epsilon_greedy(Qtable, 36, epsilon, rng) for _ in range(10_000)]
    share = np.bincount(actions, minlength=4) / len(actions)
    print(f"epsilon={epsilon:.1f}: share of each action {np.round(share, 2)}, "
          f"expected for up {1 - epsilon + epsilon / 4:.3f}")

# %% [markdown]
# The random generator `rng` is passed in on purpose: seeding it (`np.random.default_rng(0)`)
# makes every choice, and so a whole training run, repeatable.
#
# ## Decaying epsilon
#
# Early on the agent knows little and should explore a lot; later it should mostly use what
# it learned. The article lowers epsilon once per episode, exponentially (an
# [*epsilon decay*](glossary.ipynb#epsilon-decay)):
#
# $$\varepsilon(\text{episode}) = \varepsilon_{\min} + (\varepsilon_{\max} - \varepsilon_{\min})\, e^{-\lambda \cdot \text{episode}}$$
#
# with $\varepsilon_{\max} = 1$, $\varepsilon_{\min} = 0.05$ and decay rate $\lambda = 0.0005$, the
# defaults of `Config`. In code:

# %%
print(inspect.getsource(decay_epsilon))

# %%
# NBVAL_CHECK_OUTPUT
config = Config()
print([round(decay_epsilon(e, config.min_epsilon, config.max_epsilon, config.decay_rate), 3)
       for e in (0, 1_000, 2_000, 6_000, 10_000, 100_000)])

# %% [markdown]
# After the 2,000 episodes our `make run` uses (in Colab, the same command in a cell:
# `!python -m qlearn_helpers train`), epsilon is still about 0.4: the agent still
# explores a lot while it trains, even though its *greedy* policy already walks the best path
# (chapter 6 shows it scoring -13 after those 2,000 episodes). Around episode 6,000 it is down
# to about 0.1, close to its floor of 0.05. The curve with the article's values:

# %%
def draw_decay(max_epsilon=1.0, min_epsilon=0.05, decay_rate=0.0005, episodes=20_000):
    x = np.arange(episodes)
    y = [decay_epsilon(e, min(min_epsilon, max_epsilon), max_epsilon, decay_rate) for e in x]
    fig, ax = plt.subplots(figsize=(7, 3), layout="constrained")
    ax.plot(x, y, label="epsilon")
    ax.axhline(min_epsilon, ls=":", color="gray", label="floor, min_epsilon")
    ax.set(xlabel="episode", ylabel="epsilon (chance of a random move)", ylim=(0, 1.05),
           title=f"epsilon at episode 1,000: {y[min(1000, episodes - 1)]:.3f}")
    ax.legend()
    plt.show()


draw_decay()

# %% [markdown]
# ## Move the sliders
#
# Change the values and watch the curve. What decay rate brings epsilon near its floor within
# 1,000 episodes? (Run the notebook to use the sliders; the picture above is the same curve at
# the article's values.)

# %%
_ = widgets.interact(
    draw_decay,
    max_epsilon=widgets.FloatSlider(value=1.0, min=0.0, max=1.0, step=0.05),
    min_epsilon=widgets.FloatSlider(value=0.05, min=0.0, max=1.0, step=0.01),
    decay_rate=widgets.FloatLogSlider(value=0.0005, base=10, min=-5, max=-1, step=0.1,
                                      readout_format=".5f"),
    episodes=widgets.IntSlider(value=20_000, min=500, max=100_000, step=500),
)

# %% [markdown]
# ## Recap
#
# - A greedy learner explores by itself only while its table is optimistic: on the cliff a zero
#   table is, on the lake it is not, and a start of -100 is not on the cliff either.
# - Ties go to the lowest action here; on a fresh table that rule decides the first moves.
# - Epsilon-greedy: random with probability $\varepsilon$ (each action $\varepsilon / 4$), else
#   the greedy action. Pass a seeded `rng` so runs repeat exactly.
# - Epsilon decays per episode from $\varepsilon_{\max}$ towards $\varepsilon_{\min}$.
#
# ## Try this
#
# 1. Train the greedy cliff learner with `greedy.replace(initial_value=-5.0)`, then `-20.0`, and
#    evaluate each as in the first cell. Look for one that still scores -13 and one stuck at -99.
#    The true values of the moves that do not fall lie between -1 and about -10.7 (the top-left
#    corner's `Q_star[0]`): which start is above most of them, and which is below all of them?
# 2. Give the lake learner `greedy_lake.replace(initial_value=0.01)`, still with epsilon 0. Look
#    at how many of the 200 episodes reach the goal: is a tiny optimism enough?
# 3. In the share cell, set `Qtable[36] = 0` (a four-way tie) and count again. Look for *up*
#    getting $1 - 3\varepsilon/4$ and the others $\varepsilon/4$: the tie goes to *up*, which then
#    plays the part of the greedy action.
# 4. With the sliders, set the decay rate to 0.005. Look for epsilon near its floor by episode
#    1,000.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("03_epsilon_greedy")

# %% [markdown]
# <!-- answer key of quiz 03_epsilon_greedy: written from qlearn_helpers/grading/quizzes/03_epsilon_greedy.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. With epsilon = 0.2 and 4 actions, how often does epsilon-greedy take the greedy action?**
#
# - (a) 0.8 + 0.2 / 4 = 0.85 of the time.
# - (b) 0.8 of the time.
# - (c) 0.2 of the time.
#
# <details><summary>Answer</summary>
#
# **(a) 0.8 + 0.2 / 4 = 0.85 of the time.** 0.8 from the greedy branch, plus 0.05 when the random branch happens to pick it too.
#
# - Not (b): The random branch can pick the greedy action as well: add 0.2 / 4.
# - Not (c): 0.2 is the chance of the random branch, not of the greedy action.
#
# </details>
#
# **2. Epsilon is 0 from the start. Why does the agent still find the 13-step path on the cliff?**
#
# - (a) It does not: a greedy agent never learns.
# - (b) Every true value is negative, so the zeros are optimistic: each tried move looks worse than the untried ones.
# - (c) The cliff pushes it to the goal.
#
# <details><summary>Answer</summary>
#
# **(b) Every true value is negative, so the zeros are optimistic: each tried move looks worse than the untried ones.** An action's value drops below 0 once tried, so the greedy choice moves on to another.
#
# - Not (a): The cell shows -13 after 50 greedy episodes on the cliff; it fails on FrozenLake instead.
# - Not (c): The cliff sends it back to the start, not forward.
#
# </details>
#
# **3. Why does the greedy agent never find FrozenLake's goal from a zero table?**
#
# - (a) The lake is slippery.
# - (b) Its discount is too small.
# - (c) Every reward it meets is 0, so every value stays 0, and ties always pick the same move.
#
# <details><summary>Answer</summary>
#
# **(c) Every reward it meets is 0, so every value stays 0, and ties always pick the same move.** Nothing ever makes one action look better, and argmax breaks ties towards action 0 (left).
#
# - Not (a): The lake in that cell is not slippery; it is deterministic.
# - Not (b): No reward ever arrives, so the discount has nothing to discount.
#
# </details>
#
# **4. What does a start of -100 in every cell do to the greedy learner on the cliff?**
#
# - (a) It is pessimistic: tried moves look better than untried ones, so the agent repeats them and never reaches the goal.
# - (b) Nothing: the start value does not matter.
# - (c) It teaches the agent the safe path along the top row.
#
# <details><summary>Answer</summary>
#
# **(a) It is pessimistic: tried moves look better than untried ones, so the agent repeats them and never reaches the goal.** A tried move's value rises above -100, so the greedy choice keeps taking it: the agent goes up and pushes the top-left wall until the 99-step cap, and evaluates at -99.
#
# - Not (b): With epsilon 0 it decides everything; the cell shows -99 instead of -13.
# - Not (c): It learns no path at all: it never reaches the goal, so its greedy evaluation is -99, the 99-step cap.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 3 — epsilon-greedy](../exercises/03_epsilon_greedy.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/03_epsilon_greedy.ipynb))
# and write `epsilon_greedy` and `decay_epsilon`; the checkers tell you what to fix. Worked
# versions are in `solutions/`, for afterwards.
#
# **Next:** [Chapter 5 — The update rule and the training loop](05_training.ipynb): how the
# values in the table are learned.
