# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/11_capstone.ipynb)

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
# # Exercise 11 — The capstone
#
# Two worlds, your choices. For the slippery 8 × 8 FrozenLake (`FrozenLake8x8-v1`) and for
# Taxi, write a function that returns an algorithm (one of `ALGORITHMS`) and a `Config` with
# every hyperparameter you choose. `check_capstone(your_function)` trains with them,
# `train(make_env(config.env_id), config, algorithm=algorithm)`, prints how long that took,
# and grades the greedy policy of the table:
#
# - **exactly**: its expected return (`greedy_return`, no sampling) as a share of the best any
#   policy can do within the world's 200-step cap, measured from a floor (0 on the lake,
#   -200 on Taxi: chapter 11 explains why);
# - **by sampling**, beside it: 1,000 greedy episodes on fixed reset seeds, the same for
#   everyone, with a 95 % confidence interval.
#
# 95 % of the best possible passes. Below that, the checker says what held you back, from
# your own settings and training. The graders' hidden test runs the check on two other sets
# of evaluation seeds, and each time also retrains your choices twice with other seeds: the
# median of the three shares (yours and the two retrained) must pass too. A table that passed
# by the luck of its seed does not; one unlucky retrained seed does not fail a good recipe.
#
# Chapter 11 shows what the best possible is, what a table can reach with each discount, and
# what held a first attempt back. Everything you learned in chapters 3 to 8 counts here.

# %%
import matplotlib.pyplot as plt

from qlearn_helpers import ALGORITHMS, Config
from qlearn_helpers.course.plots import plot_moving_average
from qlearn_helpers.grading.capstone import CAPSTONE_WORLDS, check_capstone, log_capstone

print("algorithms:", ", ".join(ALGORITHMS))
print("worlds:", ", ".join(world.env_id for world in CAPSTONE_WORLDS.values()))


# %% [markdown]
# ## FrozenLake8x8, slippery
#
# `lake_choices()` returns `(algorithm, config)`, the config with `env_id="FrozenLake8x8-v1"`
# and `max_steps=200`.

# %%
def lake_choices():
    """The algorithm and hyperparameters for FrozenLake8x8-v1."""
    ### BEGIN SOLUTION
    # The goal is far and a third of all moves slip, so: a discount close to 1 (0.997: a perfect
    # table with it reaches 97.4 % of the best possible), optimistic starts (1.0, above every
    # true value) instead of random exploration, which finds the goal about once in 500
    # episodes, a small step (0.05) that averages over many slips, and episodes enough for it.
    # Trained 128 times with other seeds (train_many), these settings reached the pass mark 124
    # times; a hidden check fails them only if both of its retrained runs miss: about 1 in 1,000.
    return "q_learning", Config(env_id="FrozenLake8x8-v1", n_training_episodes=12_000,
                                learning_rate=0.05, discount_factor=0.997, max_steps=200,
                                max_epsilon=0.0, min_epsilon=0.0, decay_rate=0.0, initial_value=1.0,
                                seed=1)
    ### END SOLUTION


# %%
lake_grade = check_capstone(lake_choices)
### BEGIN HIDDEN TESTS
for seed in (1, 2):  # each: other evaluation seeds, and your choices retrained twice more
    check_capstone(lake_choices, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# These settings train for about 13 s on the machine that ran this notebook (the first line
# above says how long yours took): 12,000 episodes, about 1.2 million steps. The hidden test's
# four retrained runs take a few seconds more, with `train_many`.
#
# The grade keeps what training returned, `lake_grade.result`, with its curves:

# %%
fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
plot_moving_average(ax, lake_grade.result.episode_returns, 500, "FrozenLake8x8 while training",
                    "share of episodes reaching the goal", "episode")
plt.show()


# %% [markdown]
# ## Taxi
#
# `taxi_choices()` returns `(algorithm, config)`, the config with
# `env_id=CAPSTONE_WORLDS["Taxi"].env_id` (Taxi-v3 or Taxi-v4, whichever this Gymnasium has;
# printed above) and `max_steps=200`.

# %%
def taxi_choices():
    """The algorithm and hyperparameters for Taxi."""
    ### BEGIN SOLUTION
    # Moves are certain, so a large step is safe (0.7), and a passenger's trip is short, so a
    # discount of 0.95 is enough (a perfect table with it is the best possible). Epsilon decays
    # over about 1,500 episodes; 3,000 leave time to settle every start.
    return "q_learning", Config(env_id=CAPSTONE_WORLDS["Taxi"].env_id, n_training_episodes=3_000,
                                learning_rate=0.7, discount_factor=0.95, max_steps=200,
                                decay_rate=0.003, min_epsilon=0.01, seed=0)
    ### END SOLUTION


# %%
taxi_grade = check_capstone(taxi_choices)
### BEGIN HIDDEN TESTS
for seed in (1, 2):
    check_capstone(taxi_choices, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# Taxi's 3,000 episodes train in about 1 s: its trips are short and its moves certain.
#
# ## Your place on the leaderboard
#
# `log_capstone` writes both grades as one W&B run whose summary holds `capstone/score`, the
# mean of your two shares. It runs **offline** unless you ask otherwise: nothing leaves your
# machine, and nothing waits for a login. To join your class's leaderboard, once you have run
# `wandb login` (in Colab: added your W&B API key as a secret named `WANDB_API_KEY`, the key
# icon in the left bar), call it with `mode="online"`, your class's project and team, and your
# name (chapter 11 says how the class sorts the runs):
#
# ```python
# log_capstone([lake_grade, taxi_grade], mode="online", project="qlearn-capstone",
#              entity="<your class's W&B team>", name="<your name>")
# ```

# %%
summary = log_capstone([lake_grade, taxi_grade], mode="offline", directory="runs")
print(f"capstone/score = {summary['capstone/score']:.4f}")
