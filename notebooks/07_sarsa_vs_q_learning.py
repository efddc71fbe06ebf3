# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/07_sarsa_vs_q_learning.ipynb)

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
# # Chapter 7 — SARSA vs Q-learning on the cliff
#
# **In this chapter you will**
# - Meet SARSA and Expected SARSA, Q-learning's on-policy relatives.
# - Reproduce Sutton & Barto's cliff-walking comparison (Example 6.6) over 200 runs in seconds.
# - See why Q-learning's *training* reward is worse while its *path* is better.
# - Count the paths the runs really learned, and the runs whose greedy policy loops.
# - Check learned tables against the exact optimum, and see when a fixed step size gets there.
#
# Reference: R. S. Sutton and A. G. Barto, *Reinforcement Learning: An Introduction*, 2nd
# edition (2018), Example 6.6 (cliff walking) and Section 6.6 (Expected Sarsa).

# %%
import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import Config, make_env, train, transition_table
from qlearn_helpers.course.experiments import (
    BOOK_CLIFF,
    alpha_sweep,
    common_greedy_paths,
    compare_algorithms,
    greedy_path,
    looping_runs,
    loops,
)
from qlearn_helpers.course.many_runs import evaluate_many
from qlearn_helpers.course.oracle import value_iteration
from qlearn_helpers.course.plots import cell_roles, plot_learning_curves, plot_paths

# %% [markdown]
# ## Three targets
#
# All three methods update $Q(s, a) \leftarrow Q(s, a) + \alpha\,(\text{target} - Q(s, a))$;
# they differ in how they value the next state $s'$:
#
# | method | target | learns the value of |
# |---|---|---|
# | Q-learning | $r + \gamma \max_{a'} Q(s', a')$ | the greedy policy ([off-policy](glossary.ipynb#off-policy)) |
# | [SARSA](glossary.ipynb#sarsa) | $r + \gamma\, Q(s', a')$, with $a'$ the action it will really take | the epsilon-greedy policy it follows ([on-policy](glossary.ipynb#on-policy)) |
# | [Expected SARSA](glossary.ipynb#expected-sarsa) | $r + \gamma \sum_{a'} \pi(a' \mid s')\, Q(s', a')$ | the epsilon-greedy policy, without the noise of sampling $a'$ |
#
# As before, the future term is dropped after a terminal transition. `train(...,
# algorithm="sarsa")` and `train_many` run all three with the same loop and schedule.
#
# ## The book's experiment
#
# Epsilon stays at 0.1, $\alpha = 0.5$, $\gamma = 1$, 500 episodes. `train_many` runs 200
# independent agents in lockstep with numpy, so all three methods take a few seconds.

# %%
# NBVAL_CHECK_OUTPUT
print(BOOK_CLIFF)
results = compare_algorithms("CliffWalking-v1", BOOK_CLIFF, n_runs=200, seed=0)

# %%
fig, ax = plt.subplots(figsize=(9, 4.5), layout="constrained")
plot_learning_curves(ax, {alg: r.episode_returns for alg, r in results.items()}, smooth=10,
                     ylim=(-100, 0))
ax.set_title("CliffWalking, epsilon = 0.1, alpha = 0.5: reward collected while learning")
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
for alg, r in results.items():
    print(f"{alg:15} mean reward per episode, episodes 100-500: "
          f"{r.episode_returns[:, 100:].mean():6.1f}")

# %% [markdown]
# As in the book, SARSA collects more per episode while it learns (about -28 here) than
# Q-learning (about -50). Expected SARSA does better than both (about -21).
#
# ## Which paths did they learn?
#
# Each run has its own table, so each run has its own greedy path. We follow every run's greedy
# policy from the start and count the paths. A path that comes back to a state it has visited
# will go round forever: that run's greedy policy *loops* and never reaches the goal.

# %%
# NBVAL_CHECK_OUTPUT
model = transition_table(make_env())
reaching = {}  # per algorithm: (path, share of runs) of every path that reaches the goal, most common first
for alg, r in results.items():
    reaching[alg] = [(p, share) for p, share in common_greedy_paths(r.Qtables, model, top=None)
                     if not loops(p)]
    common = ", ".join(f"{len(p) - 1} steps: {share * len(r.Qtables):.0f}" for p, share in reaching[alg][:3])
    print(f"{alg:15} runs that loop: {looping_runs(r.Qtables, model).sum():3d} of "
          f"{len(r.Qtables)};  {len(reaching[alg])} different paths to the goal, most common: {common}")

# %% [markdown]
# > **Theory: on-policy and off-policy, in one picture** (Sutton & Barto, 2018, §6.4, §6.5,
# > Example 6.6)
# >
# > Both follow the same epsilon-greedy behaviour. Q-learning's target uses
# > $\max_{a'} Q(s', a')$, the action a greedy policy *would* take, so it learns the values of
# > the greedy policy while behaving otherwise: **off-policy**. SARSA's target uses
# > $Q(s', a')$ with the $a'$ it really takes next, random ones included, so it learns the values
# > of the policy it follows: **on-policy**.
# >
# > *Intuition:* Q-learning asks "how good is this path if I never slip?", SARSA asks "how good
# > is it for me, who takes a random action one step in ten?". The picture shows the answers: the most common
# > greedy path of each method (the two most common for SARSA), with how many of the 200 runs
# > learned exactly that path.

# %%
paths = {}
for alg, found in reaching.items():
    for rank, (path, share) in enumerate(found[:2 if alg == "sarsa" else 1], 1):
        label = alg if rank == 1 else f"{alg}, next most common"
        paths[f"{label}: {share * 200:.0f} of 200 runs"] = path
fig, ax = plt.subplots(figsize=(11, 3.6), layout="constrained")
plot_paths(ax, paths, make_env())
ax.set_title("most common greedy paths over 200 runs each (grey: cliff and goal)")
plt.show()

# %% [markdown]
# ## Why the better path earns less
#
# Q-learning learns the greedy policy's values: the shortest path, right along the cliff edge
# (13 steps), and every one of its 200 runs learned that same path. But it *follows* an
# epsilon-greedy policy: one step in ten is a random action, and on the edge one random action in
# four is *down*, into the cliff for -100 (one step in forty). Its training reward pays for that.
#
# SARSA learns the value of the epsilon-greedy policy itself, and for a policy that acts at random now
# and then the edge is a bad place. Its runs keep further from the cliff: their most common
# paths take 17 steps. They do not agree on one path (42 different ones, of 17 or 19 steps as
# the evaluation below shows), and 31 runs loop. Expected SARSA averages over
# the next action instead of sampling it: the same on-policy values, with less noise, and here
# all its runs learned one 15-step path.
#
# If epsilon decayed towards zero, both would converge to the optimal path (the book says so
# in Example 6.6); with a fixed epsilon they answer different questions.
#
# Greedy evaluation of each run says the same (a looping run is cut at 100 steps and scores
# -100). Why do 31 SARSA runs loop? With a fixed step size of 0.5, SARSA's values keep
# jittering with the random moves in its targets, so when training stops some runs' greedy
# choice in some cell is a bad one. Most of those runs push against the edge of the grid and
# stay where they are; the others go back and forth between two cells:

# %%
# NBVAL_CHECK_OUTPUT
for alg, r in results.items():
    greedy = evaluate_many("CliffWalking-v1", r.Qtables, 1, 100)[:, 0]
    values, counts_of = np.unique(greedy, return_counts=True)
    print(f"{alg:15}", ", ".join(f"{int(v)}: {c} runs" for v, c in zip(values, counts_of)))
cycles = []  # for each looping SARSA run: how many cells its loop goes round
for q in results["sarsa"].Qtables:
    path = greedy_path(q, model)
    if loops(path):
        cycles.append(len(path) - 1 - path.index(path[-1]))
print(f"SARSA's {len(cycles)} looping runs: {cycles.count(1)} stay in one cell (pushing against the "
      f"grid's edge), {cycles.count(2)} go back and forth between two cells")

# %% [markdown]
# Averaging the 200 tables first would draw one tidy path and hide all this: the 31 runs that
# loop and the 42 different paths (Try this 3 draws it). Counting the runs' own paths shows what
# they really learned.
#
# ## Step size: a reduced version of the book's comparison
#
# The book (Section 6.6, Figure 6.3) compares the methods across step sizes $\alpha$. Here:
# the mean reward of the first 100 episodes (the book's *interim performance*), 50 runs per
# point. The book averages 50,000 runs, and adds a long-run curve over 100,000 episodes that
# would take minutes here.

# %%
alphas = np.round(np.arange(0.1, 1.01, 0.1), 1)
interim = alpha_sweep("CliffWalking-v1", BOOK_CLIFF.replace(n_training_episodes=100), alphas,
                      n_runs=50, seed=0)
fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
for alg, values in interim.items():
    ax.plot(alphas, values, marker="o", label=alg)
ax.set(xlabel="step size alpha", ylabel="mean reward, first 100 episodes", title="interim performance")
ax.grid(alpha=0.3)
ax.legend()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print("alpha          " + "".join(f"{a:7.1f}" for a in alphas))
for alg, values in interim.items():
    print(f"{alg:15}" + "".join(f"{v:7.1f}" for v in values))

# %% [markdown]
# Expected SARSA is best at every step size and keeps improving as $\alpha$ grows, up to
# $\alpha = 1$: it has no sampled next action in its target, and on the cliff, where moves
# are certain, that leaves no noise for a large step to amplify. Q-learning collects the
# least at every step size shown here.
#
# ## Is the table right? The exact oracle
#
# The world is small and its model is known (`env.unwrapped.P`), so value iteration (chapter
# 4) gives the optimal values $Q^*$ exactly. Then we watch Q-learning's table approach $Q^*$
# as it trains, with the article's settings (a fixed step size $\alpha = 0.7$ and epsilon
# decaying towards 0.05), except that episodes may last 200 steps instead of 99, so that long
# slippery episodes are not cut short, and each stretch of training below has its own seed.

# %%
# NBVAL_CHECK_OUTPUT
env = make_env()
config = Config()  # the article's values, gamma 0.95
Q_star, V_star = value_iteration(env, config.discount_factor)
print(f"V*(start) = {V_star[36]:.4f}, the discounted value of 13 steps at -1")

# %% [markdown]
# > **Theory: when tabular Q-learning [converges](glossary.ipynb#convergence)** (Sutton & Barto, 2018, §6.5 and eq. 2.7 in
# > §2.5; Watkins and Dayan, 1992)
# >
# > Q-learning's table converges to $Q^*$ (with probability 1) when every state-action pair
# > keeps being updated forever, and each pair's step sizes $\alpha_1, \alpha_2, \dots$ satisfy
# >
# > $$\sum_t \alpha_t = \infty, \qquad \sum_t \alpha_t^2 < \infty$$
# >
# > (for example $\alpha_t = 1/t$). SARSA learns about the policy it follows, so it also needs
# > that policy to become greedy in the limit while still exploring every action, for example
# > with $\varepsilon = 1/t$ (§6.4; the proof is Singh, Jaakkola, Littman and Szepesvári,
# > 2000). Such a policy is called [*GLIE*](glossary.ipynb#glie), "greedy in the limit with
# > infinite exploration".
# >
# > *Intuition:* shrinking steps average out the noise in the targets; never-ending exploration
# > makes sure no pair is left out.
# >
# > Our epsilon never drops below 0.05, so every pair keeps being tried. The step size stays
# > at 0.7, which breaks the second condition, yet on the deterministic cliff the table gets
# > there anyway: once the next state's values settle, each target is always the same number,
# > so there is no noise to average out. On the slippery cliff the target depends on where the
# > agent slipped, and a fixed step keeps chasing the latest sample:

# %%
# NBVAL_CHECK_OUTPUT
checkpoints = [25, 50, 100, 200, 400, 800, 1600]
errors_of = {}  # per world: the largest error at each checkpoint
for env_id in ("CliffWalking-v1", "CliffWalkingSlippery-v1"):
    world, settings = make_env(env_id), config.replace(env_id=env_id, max_steps=200)
    Q_exact, _ = value_iteration(world, settings.discount_factor)
    stand = np.flatnonzero(cell_roles(transition_table(world)) == "stand")
    best = Q_exact[stand].argmax(axis=1)
    Qtable, errors, done = None, [], 0
    for n in checkpoints:  # keep training the same table, n episodes in total
        result = train(world, settings.replace(n_training_episodes=n - done, seed=n), Qtable,
                       progress=False)
        Qtable, done = result.Qtable, n
        errors.append(np.abs(Qtable[stand, best] - Q_exact[stand, best]).max())
    errors_of[env_id] = errors
    print(f"{env_id:24} largest error after {checkpoints[-1]} episodes: {errors[-1]:.3g}")

# %%
fig, ax = plt.subplots(figsize=(7, 3.8), layout="constrained")
for env_id, errors in errors_of.items():
    ax.semilogy(checkpoints, np.maximum(errors, 1e-16), marker="o", label=env_id)
ax.set(xlabel="episodes trained", ylabel="max |Q - Q*| (best action, each cell)",
       title="fixed step size 0.7: exact on the cliff, not when slippery")
ax.grid(alpha=0.3)
ax.legend()
plt.show()

# %% [markdown]
# (Each stretch of training restarts epsilon's decay from its maximum, which only helps
# exploration. On the plain cliff the error is 0 after 1,600 episodes, drawn at the bottom of
# the log scale, where it already is at 800; on the slippery cliff it is still about 5 reward
# units after 1,600 episodes.)
#
# ## Recap
#
# - Q-learning is off-policy: it learns the greedy policy's values while exploring.
# - SARSA and Expected SARSA are on-policy: they learn the values of the exploring policy,
#   so with a fixed epsilon they prefer a safer path and collect more reward while learning.
# - Count what the runs learned; an averaged table can hide the runs that loop.
# - Value iteration gives the exact $Q^*$ of a known model: a check on any learned table. A
#   fixed step size reaches it on a deterministic world, not on a stochastic one.
#
# ## Try this
#
# 1. Run `compare_algorithms` with `BOOK_CLIFF.replace(learning_rate=0.1)` and count the loops
#    with `looping_runs`. Does a smaller step calm the jitter? Look for SARSA's loops falling
#    from 31 to 12, and for something new: 5 Expected SARSA runs now loop, because a small step
#    also learns more slowly. Give it `n_training_episodes=2_000` as well, and no run loops.
# 2. Use `BOOK_CLIFF.replace(min_epsilon=0.01, max_epsilon=0.01)` (less exploration). Look for
#    SARSA's most common path moving a row closer to the cliff edge (15 steps instead of 17),
#    and for most Expected SARSA runs taking Q-learning's 13-step path along the edge.
# 3. Draw `greedy_path(results["sarsa"].Qtables.mean(axis=0), model)` with `plot_paths`: the
#    path of the averaged table. Here it is SARSA's most common path, which 57 of the 200 runs
#    take; look for what it does not show: the 31 runs that loop.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("07_sarsa_vs_q_learning")

# %% [markdown]
# <!-- answer key of quiz 07_sarsa_vs_q_learning: written from qlearn_helpers/grading/quizzes/07_sarsa_vs_q_learning.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. Which target makes SARSA on-policy?**
#
# - (a) r alone.
# - (b) r + gamma * Q(s', a'), with a' the action it will really take next.
# - (c) r + gamma * max Q(s', .).
#
# <details><summary>Answer</summary>
#
# **(b) r + gamma * Q(s', a'), with a' the action it will really take next.** It learns the values of the policy it follows, random moves included.
#
# - Not (a): That is the target after a terminal transition, for every method.
# - Not (c): That is Q-learning's target: the greedy policy's value.
#
# </details>
#
# **2. With epsilon fixed at 0.1, why does Q-learning collect less reward while it trains?**
#
# - (a) Its step size is larger.
# - (b) It walks the edge of the cliff, where its random actions (one step in ten) sometimes drop it for -100.
# - (c) It has not learned the shortest path.
#
# <details><summary>Answer</summary>
#
# **(b) It walks the edge of the cliff, where its random actions (one step in ten) sometimes drop it for -100.** Its target values the greedy path; its behaviour still explores.
#
# - Not (a): All three use alpha = 0.5 in the book's experiment.
# - Not (c): Its greedy path is the shortest, 13 steps.
#
# </details>
#
# **3. Why does a fixed step size alpha still reach Q* on the cliff with Q-learning?**
#
# - (a) Because epsilon decays.
# - (b) The world is deterministic: once the next values settle the target has no noise, so a fixed step converges.
# - (c) Fixed step sizes always converge.
#
# <details><summary>Answer</summary>
#
# **(b) The world is deterministic: once the next values settle the target has no noise, so a fixed step converges.** Decreasing step sizes are needed to average out noise, and here the target has none.
#
# - Not (a): Epsilon decays on the slippery cliff too, and there the error stays: exploration decides which pairs get updated, not whether a fixed step settles.
# - Not (c): In a stochastic world a fixed step keeps jittering around Q*.
#
# </details>
#
# **4. Why count the runs' own greedy paths instead of drawing the path of the averaged table?**
#
# - (a) An average of tables need not be any run's table; its path may be one no run takes.
# - (b) Averaging tables is not allowed in numpy.
# - (c) All runs learn the same path.
#
# <details><summary>Answer</summary>
#
# **(a) An average of tables need not be any run's table; its path may be one no run takes.** Counting shows what the runs really learned, and how many loop.
#
# - Not (b): It is allowed; it just answers another question.
# - Not (c): They do not: some SARSA runs loop without reaching the goal.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 7 — SARSA](../exercises/07_sarsa.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/07_sarsa.ipynb))
# and write `sarsa_update`; its checker tells you what to fix. A worked version is in
# `solutions/`, for afterwards.
#
# **Next:** [Chapter 8 — Beyond CliffWalking](08_beyond_cliffwalking.ipynb): the same helpers
# on slippery and other worlds.
