# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/12_cartpole_bins.ipynb)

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
# # Chapter 12 — Where tables end: CartPole in bins
#
# **In this chapter you will**
# - Meet CartPole, whose four observations are real numbers, and see why a table cannot hold it as it is.
# - Cut its observations into bins with an observation wrapper, and choose ranges for the two speeds, which have no bounds.
# - Train Q-learning on the binned world and see the number of bins decide the result: too few, and states that need different pushes share a cell; too many, and most cells are never visited.
# - Report the honest result: the mean of 100 greedy episodes on fixed seeds, with its confidence interval, against a random policy and the world's `reward_threshold`.
# - See why a table stops working as dimensions are added, and what replaces it: function approximation, DQN and Double DQN.
#
# References: A. G. Barto, R. S. Sutton and C. W. Anderson, "Neuronlike adaptive elements that
# can solve difficult learning control problems", *IEEE Transactions on Systems, Man, and
# Cybernetics* 13 (1983), the cart-pole problem that Gymnasium's CartPole follows; V. Mnih et
# al., "Human-level control through deep reinforcement learning", *Nature* 518 (2015), DQN.

# %%
import time

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import Config, QLearnError, evaluate_agent, make_env, train
from qlearn_helpers.binning import CARTPOLE_RANGES

notebook_start = time.perf_counter()

# %% [markdown]
# ## A world without a table
#
# In `CartPole-v1` a pole stands on a cart; the agent pushes the cart left (action 0) or right
# (1) and earns +1 for every step the pole stays up. The episode ends when the pole leans more
# than 12 degrees or the cart leaves the track, and is cut after 500 steps. Every earlier world
# told the agent which of at most 500 cells it was in; CartPole tells it four real numbers:
# cart position, cart velocity, pole angle and pole angular velocity. There is no list of
# states to give a row each, and `make_env` says so:

# %%
# NBVAL_CHECK_OUTPUT
try:
    make_env("CartPole-v1")
except QLearnError as err:
    print(err)

# %%
# NBVAL_CHECK_OUTPUT
raw = gym.make("CartPole-v1")
space, cartpole = raw.observation_space, raw.unwrapped
print("observation space:", space)
for name, low, high in zip(("cart position", "cart velocity", "pole angle", "angular velocity"),
                           space.low, space.high):
    print(f"  {name:17} from {low:11.4g} to {high:11.4g}")
print(f"episode ends at |position| > {cartpole.x_threshold} or |angle| > "
      f"{cartpole.theta_threshold_radians:.4f} rad (12 degrees); cut after {raw.spec.max_episode_steps} steps")
print("reward_threshold:", raw.spec.reward_threshold)

# %% [markdown]
# ## Cutting observations into bins
#
# [Binning](glossary.ipynb#binning) gives the table its rows back. Each dimension's range is
# cut into a few bins of equal width, and each observation becomes the number of the cell it
# falls into, the bin indices combined like the digits of a number. `BinObservation` is a
# Gymnasium *observation wrapper*: it changes what `reset` and `step` return, nothing else, so
# `train` and `evaluate_agent` work on the binned world unchanged. `make_env("CartPole-v1",
# bins=...)` wraps CartPole with it, one bin count per dimension (1 ignores a dimension).
#
# Each dimension needs a range. Position and angle have natural ones: the limits at which the
# episode ends, ±2.4 and ±0.21 rad (Gymnasium's own bounds are twice that, and a table would
# waste half its bins on values that end the episode). The two speeds have no bounds at all.
# The range should hold the speeds the agent really meets, which are largest early on, when it
# acts almost at random; values outside still count, in the edge bins. Here are the speeds of a
# random policy over 200 episodes:

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(0)
seen = []
for episode in range(200):
    observation, _ = raw.reset(seed=10_000 + episode)
    done = False
    while not done:
        seen.append(observation)
        observation, _, terminated, truncated, _ = raw.step(int(rng.integers(2)))
        done = terminated or truncated
speeds = np.abs(np.array(seen)[:, [1, 3]])
for name, column in zip(("cart velocity", "angular velocity"), speeds.T):
    print(f"{name:17} 99th percentile {np.quantile(column, 0.99):.2f}, largest {column.max():.2f}, "
          f"within ±2: {np.mean(column <= 2):.1%} of {len(column):,} observations")
print("the course's ranges:", CARTPOLE_RANGES)

# %% [markdown]
# So ±2 for both speeds: it holds more than 98 % of what a random policy meets, and a wider
# range would make every bin coarser near 0, where a balancing agent spends its time. One
# observation and its cell, with 6 bins for the angle and 3 for the angular velocity:

# %%
# NBVAL_CHECK_OUTPUT
binned = make_env("CartPole-v1", bins=(1, 1, 6, 3))
cell, _ = binned.reset(seed=0)
print("raw observation:", np.round(binned.unwrapped.state, 4))
print("bin of each dimension:", binned.bin_indices(binned.unwrapped.state).tolist(), "-> cell", cell,
      "of", binned.observation_space.n)
print("angle bin edges:", np.round(binned.edges(2), 3).tolist())

# %% [markdown]
# ## What to compare with
#
# Every policy below is judged the same way: 100 greedy episodes, reset with the seeds 0 to
# 99, reporting the mean return with a 95 % [confidence interval](glossary.ipynb#confidence-interval)
# (mean ± 1.96 standard deviations / √100; the episodes are independent). Two baselines:
# pushing the same way every time (what a table of zeros does, since ties go to action 0), and
# pushing at random.

# %%
# NBVAL_CHECK_OUTPUT
SEEDS = list(range(100))


def interval(mean, std):
    half = 1.96 * std / np.sqrt(len(SEEDS))
    return f"{mean:6.1f}, 95 % CI [{mean - half:6.1f}, {mean + half:6.1f}]"


always_left = evaluate_agent(binned, 500, 100, np.zeros((18, 2)), SEEDS)
rng = np.random.default_rng(1)
random_returns = []
for seed in SEEDS:
    raw.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        _, reward, terminated, truncated, _ = raw.step(int(rng.integers(2)))
        total, done = total + reward, terminated or truncated
    random_returns.append(total)
print("always push left:", interval(*always_left))
print("push at random:  ", interval(np.mean(random_returns), np.std(random_returns)))
print("reward_threshold:", raw.spec.reward_threshold)

# %% [markdown]
# ## Q-learning on the binned world: how many bins?
#
# The same Q-learning as on every earlier world, through `env.step` (CartPole has no
# transition table, so `train_many` cannot step it): 1,000 episodes, $\alpha = 0.1$,
# $\gamma = 0.99$, epsilon decaying from 1 to 0.01. First the plainest choice, the same number
# of bins in every dimension. The wrapper counts how often each cell is seen (`visits`), so we
# also see how much of the table training reached.

# %%
# NBVAL_CHECK_OUTPUT
settings = Config(env_id="CartPole-v1", n_training_episodes=1_000, learning_rate=0.1,
                  discount_factor=0.99, max_steps=500, decay_rate=0.005, min_epsilon=0.01, seed=0)


def run(bins, config=settings):
    """Train on CartPole cut into `bins`; return the training env (with its visits) and the greedy score."""
    env = make_env("CartPole-v1", bins=bins)
    start = time.perf_counter()
    result = train(env, config, progress=False)
    seconds = time.perf_counter() - start
    score = evaluate_agent(make_env("CartPole-v1", bins=bins), 500, 100, result.Qtable, SEEDS)
    return env, result, score, seconds


same = {n: run(n) for n in (1, 2, 4, 8)}
for n, (env, result, score, seconds) in same.items():
    cells = env.observation_space.n
    print(f"{n} bins a dimension: {cells:5,} cells, {np.mean(env.visits > 0):6.1%} ever seen, "
          f"{np.mean(env.visits >= 100):6.1%} seen 100+ times; greedy {interval(*score)}")

# %%
print("seconds to train 1,000 episodes:",
      ", ".join(f"{n} bins {seconds:.1f} s" for n, (_, _, _, seconds) in same.items()))

# %% [markdown]
# One cell is one row: the table can only learn one action for every situation, and pushing
# one way topples the pole in about 9 steps. Two bins a dimension (16 cells) do much better;
# four (256 cells) better still. But eight (4,096 cells) do worse again: most of the table was
# never seen during training. A cell learns only from its own visits, so a fine table needs far
# more episodes before its cells know anything. The state-visit histogram shows it:

# %%
bands = [(0, 1, "never"), (1, 10, "1-9"), (10, 100, "10-99"), (100, 1_000, "100-999"),
         (1_000, 10_000, "1,000-9,999"), (10_000, np.inf, "10,000+")]
fig, ax = plt.subplots(figsize=(9, 4), layout="constrained")
for k, n in enumerate((2, 4, 8)):
    visits = same[n][0].visits
    shares = [100 * np.mean((visits >= low) & (visits < high)) for low, high, _ in bands]
    ax.bar(np.arange(len(bands)) + (k - 1) * 0.27, shares, width=0.27,
           label=f"{n} bins a dimension ({visits.size:,} cells)")
ax.set_xticks(range(len(bands)), [label for _, _, label in bands])
ax.set(xlabel="times a cell was seen during 1,000 training episodes", ylabel="% of the table's cells",
       title="state-visit histogram: how often training saw each cell")
ax.grid(alpha=0.3, axis="y")
ax.legend()
plt.show()

# %% [markdown]
# ## Too few bins: one cell, two different needs
#
# Uniform bins spend as many bins on the cart as on the pole. What does the pole need? Keep
# only the angle, 6 bins; only the angular velocity, 3 bins; or both:

# %%
# NBVAL_CHECK_OUTPUT
where = {bins: run(bins) for bins in ((1, 1, 6, 1), (1, 1, 1, 3), (1, 1, 6, 3))}
for bins, (env, result, score, seconds) in where.items():
    print(f"bins {bins}: {env.observation_space.n:2} cells; greedy {interval(*score)}")

# %%
print("seconds to train 1,000 episodes:",
      ", ".join(f"{bins} {seconds:.1f} s" for bins, (_, _, _, seconds) in where.items()))

# %% [markdown]
# With the angle alone the agent balances for about 40 steps, not 500. A cell that only knows
# "leaning a little to the right" holds two situations that need opposite pushes: a pole still
# falling to the right (push right, to get under it) and a pole already swinging back to the
# left (push left, or it overshoots). Only the angular velocity tells them apart, and with it
# the same 6 angle bins, in 18 cells, hold the pole up for all 500 steps of every evaluation
# episode: only two cells more than the 16 of two bins a dimension, but spent where they
# matter. (Barto,
# Sutton and Anderson's 1983 cart-pole learner also cut the state into uneven "boxes", 162 of
# them.)
#
# ## The honest result
#
# A greedy score of 500 on all 100 seeds is a statement about one trained table. The interval
# has zero width, because every episode reached the cap, and says nothing about training
# luck. So we train the 18-cell table again with two more seeds:

# %%
# NBVAL_CHECK_OUTPUT
results = {0: where[(1, 1, 6, 3)][2]}
for seed in (1, 2):
    results[seed] = run((1, 1, 6, 3), settings.replace(seed=seed))[2]
print(f"random policy:             {interval(np.mean(random_returns), np.std(random_returns))}")
for seed, score in results.items():
    print(f"18 cells, training seed {seed}: {interval(*score)}")
print(f"reward_threshold:          {raw.spec.reward_threshold}")

# %% [markdown]
# Each of the three training seeds gives a table whose greedy policy keeps the pole up for the
# full 500 steps on all 100 evaluation seeds: above the threshold of 475, against about 21 for
# random pushing. That is a real result within what was measured, and its limits are just as
# real: three training seeds, and evaluation starts drawn the way CartPole draws them (small
# random values near upright). Pushed harder, by another start or a longer episode, the
# coarse table may not hold.
#
# ## Why tables end here
#
# The table has one row per cell, and the cells multiply: $b$ bins in each of $d$ dimensions
# make $b^d$ rows, and each row must be visited often enough to learn its values.

# %%
# NBVAL_CHECK_OUTPUT
for d, world in [(4, "CartPole"), (6, "Acrobot"), (8, "LunarLander"), (14, "a 7-joint arm: angle and speed of each")]:
    print(f"{d:2} dimensions ({world}): with 6 bins each, {6 ** d:.3g} cells")

# %% [markdown]
# Four dimensions were fine. A robot with a few dozen joint angles and speeds, or a game seen
# as pixels, is far beyond any table, and beyond any number of episodes that could visit each
# cell. Worse, a table never generalises: learning that a pole leaning 5.1 degrees needs a push
# right teaches it nothing about 5.2 degrees in the next bin.
#
# [Function approximation](glossary.ipynb#function-approximation) replaces the table with a
# function of a few parameters, $Q(s, a; \theta)$, which takes the raw observation and is
# trained so that similar states get similar values: what is learned in one state carries
# over to its neighbours. With a neural network as the function, Q-learning becomes
# [DQN](glossary.ipynb#dqn): the same TD target $r + \gamma \max_{a'} Q(s', a')$, with the
# update moving the network's parameters instead of one cell (Mnih et al., 2015). Its max over
# noisy network outputs overestimates exactly as chapter 10's table did, and
# [Double DQN](glossary.ipynb#double-dqn) is chapter 10's cure with networks: one network picks
# the next action, the other values it.

# %%
print(f"this notebook ran in {time.perf_counter() - notebook_start:.0f} s here")

# %% [markdown]
# ## Recap
#
# - A Q-table needs a finite list of states; continuous observations can be cut into bins.
# - Ranges matter: the episode's own limits for position and angle, measured speeds for the
#   velocities, edge bins for the rest.
# - Too few bins merge states that need different actions; too many leave most cells unseen.
#   Bins spent on what matters (the pole's angle and its speed) beat more bins everywhere.
# - Report the mean of many greedy episodes on fixed seeds, with an interval, against a
#   random policy and the threshold, and say what the interval does not cover.
# - Tables grow exponentially with the number of dimensions; function approximation (DQN,
#   Double DQN) is what takes over.
#
# ## Try this
#
# 1. Run `run(4, settings.replace(n_training_episodes=3_000))`. Look at the greedy score and the
#    share of cells seen: do more episodes rescue the finer table? (No: more of its cells are
#    seen, 57 % instead of 47 %, but the score falls to about 189, from 221. Three times the
#    training does not make up for cells cut in the wrong places.)
# 2. Make the speed range narrow: wrap `gym.make("CartPole-v1")` yourself with
#    `qlearn_helpers.binning.BinObservation(env, (1, 1, 6, 3), [(-2.4, 2.4), (-0.5, 0.5),
#    (-0.21, 0.21), (-0.5, 0.5)])`, train on it and evaluate it as `run` does. Look for whether
#    the score changes when the middle speed bin shrinks from ±0.67 to ±0.17 rad/s. (It does
#    not: 500 on every seed again.)
# 3. Try `(3, 3, 6, 3)`, Barto, Sutton and Anderson's 162 boxes, in uniform bins. Look at how
#    many of its cells training sees, and at its score after 1,000 episodes. (44 % of the 162
#    cells; about 132, far below the 18 cells that spend nothing on the cart.)
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("12_cartpole_bins")

# %% [markdown]
# <!-- answer key of quiz 12_cartpole_bins: written from qlearn_helpers/grading/quizzes/12_cartpole_bins.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. Why does `make_env` refuse CartPole-v1 unless it is binned?**
#
# - (a) CartPole has no reward.
# - (b) Its observations are four real numbers: there is no finite list of states to give a row each.
# - (c) CartPole has too many actions.
#
# <details><summary>Answer</summary>
#
# **(b) Its observations are four real numbers: there is no finite list of states to give a row each.** A Q-table needs Discrete observations; bins turn each observation into one of finitely many cells.
#
# - Not (a): It pays +1 for every step the pole stays up.
# - Not (c): It has two: push left or push right.
#
# </details>
#
# **2. With 6 angle bins alone the agent balances about 40 steps; adding 3 angular-speed bins reaches 500. Why?**
#
# - (a) The speed bins make training longer.
# - (b) A pole still falling and a pole already swinging back can share an angle bin, and they need opposite pushes.
# - (c) More cells always help.
#
# <details><summary>Answer</summary>
#
# **(b) A pole still falling and a pole already swinging back can share an angle bin, and they need opposite pushes.** Only the angular speed tells them apart, so the table can give them different actions.
#
# - Not (a): Episodes get longer because the pole stays up; the cells are what changed.
# - Not (c): Uniform 8 bins a dimension, 4,096 cells, did worse than 4.
#
# </details>
#
# **3. Why did 8 bins a dimension (4,096 cells) learn less in 1,000 episodes than 4 (256 cells)?**
#
# - (a) The velocity ranges are wrong for 8 bins.
# - (b) Most cells were never seen in training, and a cell learns only from its own visits.
# - (c) Fine bins lose information.
#
# <details><summary>Answer</summary>
#
# **(b) Most cells were never seen in training, and a cell learns only from its own visits.** The state-visit histogram shows most of the 4,096 cells at 0.
#
# - Not (a): The ranges are the same for every bin count.
# - Not (c): They keep more of it; the trouble is learning every cell.
#
# </details>
#
# **4. Every one of 100 greedy episodes scored 500, so the interval is [500, 500]. What does it not tell you?**
#
# - (a) How much training luck there was: it is one trained table, so we trained with more seeds.
# - (b) Whether the mean is above the threshold.
# - (c) Whether the evaluation used fixed seeds.
#
# <details><summary>Answer</summary>
#
# **(a) How much training luck there was: it is one trained table, so we trained with more seeds.** The interval covers the evaluation episodes, not the training run.
#
# - Not (b): It is: 500 against 475.
# - Not (c): It did: seeds 0 to 99, the same for every table.
#
# </details>
#
# **5. How does DQN get past the table?**
#
# - (a) It stops using a TD target.
# - (b) It computes Q(s, a) with a neural network from the raw observation, so similar states share what is learned.
# - (c) It uses finer bins.
#
# <details><summary>Answer</summary>
#
# **(b) It computes Q(s, a) with a neural network from the raw observation, so similar states share what is learned.** Its TD target is still Q-learning's; the update moves the network's parameters.
#
# - Not (a): It keeps Q-learning's target, with a target network.
# - Not (c): Finer bins make the table grow as b to the power d.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# This is the last chapter, and it has no exercise: the next step is a network instead of a
# table. Before you take it, bin another world: `make_env("MountainCar-v0", bins=(20, 20))`
# works at once (its two observations have bounds), and `train` runs on it as on CartPole. Its
# reward is -1 a step until the car reaches the flag, so a table of zeros starts optimistic
# (chapter 3): find out whether that explores enough to get there. Then the [glossary](glossary.ipynb) has every term of the course in one place,
# and [chapter 10](10_double_q_learning.ipynb) the idea that Double DQN is built on.
