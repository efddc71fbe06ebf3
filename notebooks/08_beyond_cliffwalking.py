# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/08_beyond_cliffwalking.ipynb)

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
# # Chapter 8 — Beyond CliffWalking
#
# **In this chapter you will**
# - Train the same helpers on a slippery cliff, on FrozenLake (slippery and not) and on Taxi.
# - Evaluate stochastic worlds properly: many seeds, many episodes, a confidence interval.
# - Compare with each world's `reward_threshold` and with the exact optimum.
# - Sweep the step size and the exploration rate, score the sweep by greedy evaluation, and run
#   the same sweep on W&B.

# %%
import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import Config, make_env, transition_table
from qlearn_helpers.course.experiments import evaluate_runs, grid_sweep
from qlearn_helpers.course.many_runs import evaluate_many, train_many
from qlearn_helpers.course.oracle import greedy_return, value_iteration
from qlearn_helpers.course.plots import cell_roles, plot_q_table, plot_sweep
from qlearn_helpers.worlds import WORLDS

# %% [markdown]
# ## Four more worlds
#
# Nothing in the helpers is specific to the cliff: any Gymnasium world with a `Discrete`
# observation space and a `Discrete` action space has a Q-table.
#
# - **CliffWalkingSlippery-v1** — the cliff, but each move goes in the intended direction only
#   a third of the time; the other two thirds it slips to either side. The world is now
#   [*stochastic*](glossary.ipynb#stochastic).
# - **FrozenLake-v1** — reach the present across a frozen 4 × 4 lake without falling into a
#   hole; reward 1 at the goal, 0 everywhere else. Slippery by default (again a third of moves
#   go as intended); `is_slippery=False` makes it deterministic.
# - **Taxi** — pick a passenger up and drop them at their destination on a 5 × 5 map: 500
#   states, 6 actions, −1 a step, +20 for a delivery, −10 for a wrong pick-up or drop-off.
#
# Each world has hyperparameters tuned by hand, kept in one table, `WORLDS` (the explorer of
# chapter 9 reads the same table; the sweep below shows how much the values matter). The
# slippery worlds need a smaller step size (one slip should not overwrite what many steps
# taught) and more episodes. The deterministic lake takes the article's own values:

# %%
# NBVAL_CHECK_OUTPUT
worlds = {name: WORLDS[name] for name in
          ("CliffWalking, slippery", "FrozenLake, not slippery", "FrozenLake, slippery", "Taxi")}
for name, world in worlds.items():
    c = world.config
    print(f"{name:25} {world.env_id:24} episodes {c.n_training_episodes:5}  alpha {c.learning_rate}  "
          f"gamma {c.discount_factor}  decay {c.decay_rate}  {world.env_kwargs or ''}")

# %% [markdown]
# Why not a faster epsilon decay on the deterministic lake? Its only reward is at the goal. With
# a decay of 0.005 per episode instead of 0.0005, some runs stop exploring before they have
# reached the goal even once, and their tables stay all zeros (chapter 3 showed why a table of
# zeros cannot get out of that by itself). Ten runs of each:

# %%
# NBVAL_CHECK_OUTPUT
lake = worlds["FrozenLake, not slippery"]
for decay in (lake.config.decay_rate, 0.005):
    runs = train_many(lake.env_id, lake.config.replace(decay_rate=decay), n_runs=10, seed=0,
                      **lake.env_kwargs)
    never = int((runs.episode_returns.max(axis=1) == 0).sum())
    zeros = int((runs.Qtables == 0).all(axis=(1, 2)).sum())
    print(f"decay {decay}: {never} of 10 runs never reached the goal; {zeros} tables are all zeros")

# %% [markdown]
# ## Evaluating a stochastic world
#
# On the cliff one greedy episode told us everything. Here the same policy can win or lose
# by luck, so a single number means little. We train **10 independent runs** per world
# (`train_many`, each run its own seed stream) and play **500 greedy episodes** with each
# learned table. We report the mean and standard deviation over all 5,000 episodes, and a 95 %
# [confidence interval](glossary.ipynb#confidence-interval) for the mean built from the 10 run means (the runs are the independent
# units). With only 10 of them the interval uses Student's $t$ (2.26 standard errors either side,
# `student_t_95(9)`), not the normal 1.96, which would make it about 13 % too narrow. For reference, `greedy_return` computes *exactly* what the
# greedy policy of the optimal $Q^*$ (value iteration, chapter 5, with the world's discount)
# averages within the same step limit: no sampling noise in that column, the *exact optimum*.

# %%
# NBVAL_CHECK_OUTPUT
rows = []
for name, world in worlds.items():
    config, kwargs, env_id = world.config, world.env_kwargs, world.env_id
    result = train_many(env_id, config, n_runs=10, seed=0, **kwargs)
    summary = evaluate_runs(env_id, result.Qtables, 500, config.max_steps, seed=1, **kwargs)
    env = make_env(env_id, **kwargs)
    Q_star, _ = value_iteration(env, config.discount_factor)
    best = greedy_return(env, Q_star, config.max_steps)
    rows.append((name, summary, best, env.spec.reward_threshold, result))
    low, high = summary["ci95"]
    threshold = env.spec.reward_threshold
    print(f"{name:25} {summary['mean']:8.3f} ± {summary['std']:6.3f}  95% CI [{low:8.3f}, {high:8.3f}]"
          f"  exact optimum {best:8.3f}  threshold {threshold if threshold is not None else '—'}")

# %% [markdown]
# How to read it:
#
# - **FrozenLake, slippery** — the [threshold](glossary.ipynb#reward-threshold) is 0.7 (reach
#   the goal 70 % of the time). Even the exact optimum only gets there about 74 % of the time
#   within 100 steps: a third of all moves slip. Q-learning's mean, about 0.70, lands close to
#   it, and its interval contains it. The interval is wide because the runs differ: nine of the
#   ten score between 0.71 and 0.76, one only 0.36 (the cell below prints each run).
# - **FrozenLake, not slippery** — every run reaches the goal in every one of its 500
#   episodes: 1.000, with no spread at all.
# - **Taxi** — its threshold of 8 is *above* what the exact optimum averages (about 7.9):
#   the score depends on where passenger and destination happen to start, and no policy can
#   change that. A learned table whose interval contains the optimum is as good as it gets,
#   and a sample of episodes can land above 8 by luck (this interval reaches 8.1).
# - **Slippery cliff** — no threshold is defined. Next to the cliff almost any move can slip
#   into it (in the row above it, every move but *up*), so the optimal policy keeps off the
#   edge and never risks a fall (checked below); the slips still make its way long, -64.7 on average. Q-learning is not there yet
#   after 1,000 episodes: its interval, about [-81, -67], lies below the optimum.

# %%
# NBVAL_CHECK_OUTPUT
for name, summary, best, threshold, result in rows:
    world = worlds[name]
    per_run = evaluate_many(world.env_id, result.Qtables, 500, world.config.max_steps, seed=1,
                            **world.env_kwargs).mean(axis=1)
    print(f"{name:25} each run's mean:", " ".join(f"{m:.2f}" for m in per_run))

# %% [markdown]
# ## What the learned tables look like

# %%
fig, axes = plt.subplots(1, 3, figsize=(16, 3.6), layout="constrained")
for ax, (name, summary, best, threshold, result) in zip(axes, rows[:3]):
    world = worlds[name]
    plot_q_table(result.Qtables.mean(axis=0), make_env(world.env_id, **world.env_kwargs), ax=ax,
                 title=f"{name}: mean of 10 runs' tables")
plt.show()

# %% [markdown]
# On the slippery cliff the arrows keep off the edge. In the row above the cliff they point
# up: an up move that slips goes left or right along the row, never down into the cliff. The
# rows above lead right, and in the last column the agent pushes *into* the wall: a move never
# slips backwards, only to either side, so pushing right there can only stay, slip up, or slip
# down towards the goal. At the start it pushes left into the wall for the same reason: that
# can only stay or slip up. The slippery lake uses the same trick: at the top right, "up" can
# leave the agent in place or slip left, but never down into the hole below. Several of its
# arrows point away from the goal for that reason.
#
# These are the arrows of each world's averaged table (chapter 7 warned that an average can
# hide what single runs do). Compared with the exact optimal policy of each world, cell by
# cell:

# %%
# NBVAL_CHECK_OUTPUT
for name, summary, best, threshold, result in rows[:3]:
    world = worlds[name]
    env = make_env(world.env_id, **world.env_kwargs)
    model = transition_table(env)
    Q_exact, _ = value_iteration(env, world.config.discount_factor)
    cells = np.flatnonzero(cell_roles(model) == "stand")  # the cells the agent can stand on
    optimal = np.isclose(Q_exact, Q_exact.max(axis=1, keepdims=True))  # every best action, ties too
    arrows = result.Qtables.mean(axis=0).argmax(axis=1)
    wrong = int((~optimal[cells, arrows[cells]]).sum())
    per_run = [int((~optimal[cells, q.argmax(axis=1)[cells]]).sum()) for q in result.Qtables]
    line = (f"{name:25} not an optimal move: averaged table {wrong} of {len(cells)} cells, "
            f"each run's own table {per_run}")
    if world.env_id.startswith("CliffWalking"):
        moves = Q_exact[cells].argmax(axis=1)
        falls = (model.prob[cells, moves] * (model.reward[cells, moves] <= -100)).sum(axis=1)
        line += f"\n{'':25} the optimal move's chance of falling, in the worst cell: {falls.max():.2f}"
    print(line)

# %% [markdown]
# The averaged tables point the optimal way in every cell, and the optimal policy on the
# slippery cliff never risks a fall. Yet there the runs score below the optimum: each run's
# own table is off in 1 to 8 of its 37 cells, and the average smooths that away, as chapter 7
# warned. The run that is off in 8 cells is the one that scores -98. On the slippery lake, the
# run that scores 0.36 is one of the two that are off in 2 cells.
#
# ## A [sweep](glossary.ipynb#sweep): step size × exploration
#
# How much do the hyperparameters matter? For each pair of step size $\alpha$ and fixed
# exploration rate $\varepsilon$, 20 runs of 300 episodes of Q-learning on the plain cliff.
# Two scores per pair:
#
# - **greedy evaluation** — what the runs learned: each run's greedy policy played once
#   (the cliff is deterministic), cut at 100 steps, so a looping policy scores -100;
# - **training reward** — what they earned while learning: the mean reward of the last 100
#   training episodes, random moves included.

# %%
alphas = [0.1, 0.3, 0.5, 0.7, 0.9]
epsilons = [0.01, 0.05, 0.1, 0.2, 0.4]
base = Config(n_training_episodes=300, discount_factor=1.0, max_steps=1_000)
sweep = grid_sweep("CliffWalking-v1", base, alphas, epsilons, n_runs=20, eval_max_steps=100)
greedy_score, training_score = sweep.greedy, sweep.training

fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), layout="constrained")
plot_sweep(axes[0], greedy_score, alphas, epsilons, "what was learned: greedy evaluation",
           "mean greedy reward (best: -13)")
plot_sweep(axes[1], training_score, alphas, epsilons, "what was earned: last 100 training episodes",
           "mean training reward per episode")
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print("pairs whose greedy policy scores -13 in every run:", int((greedy_score == -13).sum()), "of",
      greedy_score.size)
print("alpha 0.1, mean greedy reward for each epsilon:",
      ", ".join(f"{eps}: {score:.1f}" for eps, score in zip(epsilons, greedy_score[0])))

# %% [markdown]
# The two scores disagree. By training reward, small epsilons win in every row: the agent
# with a large epsilon keeps stepping off the edge by random exploration, and that is counted.
# The rule "small epsilon is best" is built into this score. By greedy evaluation 22 of the 25
# pairs learned the best path, -13, in every run; only the smallest step size, 0.1, falls short
# with the three smallest epsilons: after 300 episodes those runs have not finished learning.
# Score a sweep by what you want to know: the policy, or the reward collected while learning.
#
# ## The same sweep on many machines: W&B Sweeps
#
# A [W&B Sweep](https://docs.wandb.ai/guides/sweeps) runs the same grid on as many machines as
# you like: the same five step sizes and five exploration rates, three seeds each (75 runs of
# 500 episodes). Each run is the course's own `train` command, an online W&B run that reports
# the greedy evaluation as `eval/mean_reward`. A sweep is coordinated by W&B's server, so it
# needs a W&B account. The sweep file ships inside the package: `python -m qlearn_helpers sweep`
# writes it as `cliffwalking.yaml` into the current folder, wherever the course is installed
# (a clone of the course also has it as `sweeps/cliffwalking.yaml`).
#
# In a terminal:
#
# ```bash
# wandb login                                 # once: paste your API key
# python -m qlearn_helpers sweep             # writes cliffwalking.yaml here
# wandb sweep cliffwalking.yaml               # prints the sweep id
# wandb agent <entity>/<project>/<sweep id>   # start one on each machine
# ```
#
# In Colab, add your W&B API key as a secret named `WANDB_API_KEY` (the key icon in the left
# bar), then run in a cell:
#
# ```ipython
# import os
# from google.colab import userdata
# os.environ["WANDB_API_KEY"] = userdata.get("WANDB_API_KEY")  # the wandb command reads it
# !python -m qlearn_helpers sweep
# !wandb sweep cliffwalking.yaml
# !wandb agent --count 5 <entity>/<project>/<sweep id>        # 5 of the 75 runs, then stop
# ```
#
# ## Recap
#
# - The helpers work on any toy-text world with discrete spaces.
# - Evaluate stochastic worlds over many runs and episodes; report a spread and an interval.
# - `reward_threshold` is a convention, not a law: compare with the exact optimum too.
# - Score a sweep by greedy evaluation; training reward also counts the exploring.
#
# ## Try this
#
# 1. Train FrozenLake, slippery, with `learning_rate=0.7` instead of 0.1 (same 10 runs, same
#    evaluation). Look at the mean and the interval: the mean drops from about 0.70 to about
#    0.53, far from the optimum of 0.74, and the interval gets about twice as wide.
# 2. Train Taxi for 500 episodes instead of 2,000. Look for the mean dropping far below the
#    optimum of about 7.9 (to about -22).
# 3. Repeat the sweep with 1,000 episodes (`base.replace(n_training_episodes=1_000)`). Look for
#    the top row of the greedy map (alpha 0.1) catching up: every pair now scores -13, while
#    the training-reward map keeps its pattern.
#
# ## Check yourself


# %%
from qlearn_helpers.grading.quiz import quiz

quiz("08_beyond_cliffwalking")

# %% [markdown]
# <!-- answer key of quiz 08_beyond_cliffwalking: written from qlearn_helpers/grading/quizzes/08_beyond_cliffwalking.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. Why report a confidence interval on slippery worlds?**
#
# - (a) Because slippery worlds have no exact optimum.
# - (b) To make the numbers look better.
# - (c) The same policy wins or loses by luck, so a mean over a sample needs its uncertainty.
#
# <details><summary>Answer</summary>
#
# **(c) The same policy wins or loses by luck, so a mean over a sample needs its uncertainty.** The interval comes from the runs' means, the independent units.
#
# - Not (a): They do: value iteration still gives it, shown beside the mean.
# - Not (b): An interval shows how unsure a number is, up or down.
#
# </details>
#
# **2. Taxi's reward_threshold is 8, yet the exact optimum averages about 7.9. What follows?**
#
# - (a) The learned table is broken.
# - (b) Value iteration is wrong on Taxi.
# - (c) No policy reaches the threshold on average; a learned table near 7.9 is as good as it gets.
#
# <details><summary>Answer</summary>
#
# **(c) No policy reaches the threshold on average; a learned table near 7.9 is as good as it gets.** Where passenger and destination start is luck that no policy controls.
#
# - Not (a): Its interval contains the optimum.
# - Not (b): It is exact for the model; the threshold is a convention.
#
# </details>
#
# **3. Why score the sweep by greedy evaluation rather than training reward?**
#
# - (a) Training reward includes the exploring moves, so it favours small epsilon by construction.
# - (b) Training reward is not recorded by train_many.
# - (c) Greedy evaluation is faster.
#
# <details><summary>Answer</summary>
#
# **(a) Training reward includes the exploring moves, so it favours small epsilon by construction.** The greedy score asks what was learned; training reward asks what was earned while exploring.
#
# - Not (b): It is: episode_returns.
# - Not (c): It is cheap, but the reason is what it measures.
#
# </details>
#
# **4. On the slippery cliff, why do some arrows in the last column point into the wall?**
#
# - (a) A move never slips backwards, only sideways: pushing the wall can only stay, slip up, or slip down towards the goal.
# - (b) The agent has not learned those cells.
# - (c) The plot's arrows are drawn for FrozenLake's action numbers.
#
# <details><summary>Answer</summary>
#
# **(a) A move never slips backwards, only sideways: pushing the wall can only stay, slip up, or slip down towards the goal.** Moving down instead can slip left, out of the last column; from the row above the cliff, that is a cell where every move but up risks a fall.
#
# - Not (b): The exact optimal policy does the same: the lesson compares the arrows with it.
# - Not (c): Each world's own action numbering is used, and tested.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# This chapter has no exercise of its own. Take a world from above and tune it yourself:
# train with `train_many`, evaluate with `evaluate_runs`, and try to bring the interval closer
# to the exact optimum with fewer episodes than `WORLDS` uses. To practise the update rules
# once more, [exercise 7 — SARSA](../exercises/07_sarsa.ipynb) runs on any of these worlds.
#
# **Next:** [Chapter 9 — The explorer](09_explorer.ipynb): every knob at once, redrawn in
# seconds.
