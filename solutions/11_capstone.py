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
# Two worlds, your choices: the slippery 8 × 8 lake (`FrozenLake8x8-v1`) and Taxi in the rain
# (`Taxi-v4`, made with `is_rainy=True` by the grader). For each, write a function that returns
# an algorithm (one of `ALGORITHMS`) and a `Config` with every setting you choose.
#
# `check_capstone(your_function)` grades your **recipe**, in a fresh Python process:
#
# - it trains the recipe five times, with seeds that come from `config.seed`;
# - it grades each run's greedy table exactly: its expected return as a share of the best any
#   policy can do within 200 steps, measured from a floor (chapter 11 explains both);
# - the median run is the grade, and 95 % passes: at least three of the five runs must reach it.
#
# The report lists the five runs. When one falls short, it warns you and says what held that
# run back. The graders' hidden test runs the same check twice more, with five new runs each.
# So a recipe that passes here only by luck can fail there: make it reliable.
#
# Your function should only return its choices; the checker stops one that has not returned
# within 3 s. One check may take at most 60 s to train and grade its five runs.

# %%
import matplotlib.pyplot as plt

from qlearn_helpers import ALGORITHMS, Config
from qlearn_helpers.course.plots import plot_runs
from qlearn_helpers.grading.capstone import CAPSTONE_WORLDS, check_capstone, grade_of, log_capstone

print("algorithms:", ", ".join(ALGORITHMS))
print("worlds:", ", ".join(f"{world.env_id} ({world.weather})" for world in CAPSTONE_WORLDS.values()))


# %% [markdown]
# ## The slippery lake
#
# `lake_choices()` returns `(algorithm, config)`, the config with `env_id="FrozenLake8x8-v1"`
# and `max_steps=200`.

# %%
def lake_choices():
    """The algorithm and hyperparameters for FrozenLake8x8-v1."""
    ### BEGIN SOLUTION
    # Random exploration finds the far goal about once in 500 episodes, so: no random moves at all
    # (epsilon 0) and optimistic starting values (1.0, above every true value) instead. An untried
    # move then looks best until tried. A discount close to 1 (0.999) makes the agent value a safe,
    # slow route (its exact optimal table reaches 96.9 %). A step of 0.1 averages over the slips.
    # Measured: 394 of 400 runs (train_many) and 194 of the 200 runs of 40 checks reach the pass
    # mark; a check fails only if three of its five runs miss, about once in 10,000.
    return "q_learning", Config(env_id="FrozenLake8x8-v1", n_training_episodes=5_000, learning_rate=0.1,
                                discount_factor=0.999, max_steps=200, max_epsilon=0.0, min_epsilon=0.0,
                                decay_rate=0.0, initial_value=1.0, seed=1)
    ### END SOLUTION


# %% tags=["nbval-check-output"]
lake_grade = check_capstone(lake_choices)
### BEGIN HIDDEN TESTS
for seed in (1, 2):  # each: five new runs of your recipe
    check_capstone(lake_choices, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# The check printed how long it took, and the share of each run. Here are the five runs'
# training curves, each labelled with its grade:

# %%
# Figure: The training curves of the five runs of your lake recipe, each labelled with its graded share.
fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
plot_runs(ax, grade_of(lake_choices).returns, grade_of(lake_choices).runs, 250,
          "FrozenLake8x8: your recipe's five runs", "share of episodes reaching the goal")
plt.show()


# %% [markdown]
# ## Taxi in the rain
#
# `taxi_choices()` returns `(algorithm, config)`, the config with
# `env_id=CAPSTONE_WORLDS["Taxi"].env_id` (`Taxi-v4`) and `max_steps=200`.

# %%
def taxi_choices():
    """The algorithm and hyperparameters for the rainy Taxi-v4."""
    ### BEGIN SOLUTION
    # A slide moves the cab sideways one time in five, so a step of 0.7 (Config's) lets one slide
    # overwrite what many moves taught: 0.2 averages. A discount of 0.99 values the delivery
    # through the detours a slide causes. Epsilon decays over about 1,500 episodes to 0.01, and
    # 3,000 episodes leave time for every start to settle. Measured: all 200 runs of 40 checks
    # reach the pass mark, the worst at 99.1 %.
    return "q_learning", Config(env_id=CAPSTONE_WORLDS["Taxi"].env_id, n_training_episodes=3_000,
                                learning_rate=0.2, discount_factor=0.99, max_steps=200, decay_rate=0.002,
                                min_epsilon=0.01, seed=0)
    ### END SOLUTION


# %% tags=["nbval-check-output"]
taxi_grade = check_capstone(taxi_choices)
### BEGIN HIDDEN TESTS
for seed in (1, 2):
    check_capstone(taxi_choices, seed=seed)
### END HIDDEN TESTS

# %%
# Figure: The training curves of the five runs of your Taxi recipe, each labelled with its graded share.
fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
plot_runs(ax, grade_of(taxi_choices).returns, grade_of(taxi_choices).runs, 100,
          "Rainy Taxi: your recipe's five runs", "reward per episode")
plt.show()

# %% [markdown]
# ## Why?
#
# Why does the check train your recipe five times, instead of grading one table?
#
# <details><summary>A model answer</summary>
#
# One table depends on the luck of its seed. In chapter 11, one recipe's five runs reached
# anything from 0 % to 96.1 %. One lucky seed would have passed it, and one unlucky seed would
# fail a good recipe. The median of five runs grades the recipe itself. The hidden test's new
# runs then behave like the ones you saw, so its result is no surprise.
#
# </details>
#
# ## Your place on the leaderboard
#
# `log_capstone` writes both grades as one W&B run whose summary holds `capstone/score`, the
# mean of your two shares. It trains both recipes once more in a fresh process, and logs only
# what that gives. It runs **offline** unless you ask otherwise: nothing leaves your machine,
# and nothing waits for a login. To join your class's leaderboard, run `wandb login` once (in
# Colab: add your W&B API key as a secret named `WANDB_API_KEY`). Then pass `mode="online"`,
# your class's project and team, and your name (chapter 11 says how the class sorts the runs):
#
# ```python
# log_capstone([grade_of(lake_choices), grade_of(taxi_choices)], mode="online",
#              project="qlearn-capstone", entity="<your class's W&B team>", name="<your name>")
# ```

# %%
summary = log_capstone([grade_of(lake_choices), grade_of(taxi_choices)], mode="offline", directory="runs")
print(f"capstone/score = {summary['capstone/score']:.4f}")

# %% [markdown]
# ## Share your agent
#
# `publish_agent` (chapter 6) saves your graded lake table with its model card, its evaluation
# and a replay, as a W&B artifact. It stays on your disk until you run the `wandb sync` line it
# prints. `load_agent` reads it back and plays the card's seeds again.

# %%
from qlearn_helpers.command.publish import load_agent, publish_agent

lake = grade_of(lake_choices)
published = publish_agent(lake.Qtable, lake.config, algorithm=lake.algorithm,
                          env_options=CAPSTONE_WORLDS["FrozenLake8x8"].env_kwargs, directory="runs/agents",
                          mode="offline")
print("exact return on the card:", published.card["exact"]["greedy_return"])
print("played again, same as the card:", load_agent(published.folder).same_evaluation)
print(published.sync)
