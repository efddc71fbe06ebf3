# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/10_double_q_learning.ipynb)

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
# # Chapter 10 — Double Q-learning and maximization bias
#
# **In this chapter you will**
# - See why the largest of several noisy estimates is too high on average, on numbers whose true values are all equal.
# - Reproduce Sutton & Barto's Figure 6.5 over the book's 10,000 runs, and see which tie-breaking rule it needs.
# - Measure Q-learning's bias directly: its learned best value of state B against the true -0.1.
# - Compare Double Q-learning with Q-learning on the cliff, where the double estimate errs low instead.
# - Meet Double DQN, the same two-estimate idea with neural networks in place of tables.
#
# References: R. S. Sutton and A. G. Barto, *Reinforcement Learning: An Introduction*, 2nd
# edition (2018), Section 6.7, Example 6.7 and Figure 6.5; H. van Hasselt, "Double
# Q-learning", *Advances in Neural Information Processing Systems 23* (2010); H. van Hasselt,
# A. Guez and D. Silver, "Deep Reinforcement Learning with Double Q-learning", *AAAI* (2016).

# %%
import inspect
import time

import matplotlib.pyplot as plt
import numpy as np

from qlearn_helpers import make_env, transition_table
from qlearn_helpers.course.experiments import (
    BOOK_CLIFF,
    BOOK_MAX_BIAS,
    compare_algorithms,
    left_share,
    maximization_bias,
)
from qlearn_helpers.course.many_runs import evaluate_many, train_many
from qlearn_helpers.course.oracle import value_iteration
from qlearn_helpers.course.plots import plot_learning_curves
from qlearn_helpers.tabular import double_q_learning_update

# %% [markdown]
# ## The largest of ten noisy guesses
#
# Q-learning's target is $r + \gamma \max_{a'} Q(s', a')$: the **largest** of the next state's
# estimates. Each estimate is an average of a few noisy rewards, so some come out too high and
# some too low. The max picks the one that came out highest, so it is too high *on average*,
# even when every estimate on its own is fair. This is
# [**maximization bias**](glossary.ipynb#maximization-bias).
#
# Ten actions, each truly worth -0.1, each estimated from a few rewards drawn with mean -0.1
# and standard deviation 1 (the rewards of state B below). The max of the ten averages,
# against the true best value, -0.1:

# %%
# NBVAL_CHECK_OUTPUT
rng = np.random.default_rng(0)
trials, actions = 20_000, 10
print("samples per action | mean of the max estimate | double estimate | true best value")
for samples in (1, 5, 20, 100):
    rewards = rng.normal(-0.1, 1.0, size=(trials, actions, 2 * samples))
    first, second = rewards[:, :, :samples].mean(axis=2), rewards[:, :, samples:].mean(axis=2)
    single = first.max(axis=1)  # pick the best-looking action and report its own estimate
    double = second[np.arange(trials), first.argmax(axis=1)]  # pick with one half, value with the other
    print(f"{samples:18} | {single.mean():24.3f} | {double.mean():15.3f} | {-0.1:15}")

# %% [markdown]
# > **Theory: maximization bias, and the double estimator** (Sutton & Barto, 2018, §6.7; van
# > Hasselt, 2010)
# >
# > For estimates $X_1, \dots, X_n$ of values $\mu_1, \dots, \mu_n$, each unbiased
# > ($\mathbb{E}[X_i] = \mu_i$),
# >
# > $$\mathbb{E}\big[\max_i X_i\big] \;\ge\; \max_i \mathbb{E}[X_i] = \max_i \mu_i,$$
# >
# > because $\max_j X_j \ge X_i$ for every $i$, so $\mathbb{E}[\max_j X_j] \ge \mathbb{E}[X_i] =
# > \mu_i$ for every $i$, the largest included. It is strictly larger as soon as the noise can
# > change which estimate is largest. The **double estimator** keeps two independent
# > sets of estimates, $X^A$ and $X^B$: it *picks* $a^* = \arg\max_i X^A_i$ and *values* it with
# > the other set, $X^B_{a^*}$. Since $X^B$ knows nothing of the noise that made $a^*$ look best,
# > $\mathbb{E}[X^B_{a^*}] = \mathbb{E}[\mu_{a^*}] \le \max_i \mu_i$: it never errs high on
# > average, but it can err **low** when the actions differ.
# >
# > *Intuition:* ask the same noisy judge to choose and to grade, and the grade flatters the
# > choice. A second judge grades fairly.
# >
# > The cell above shows both: with one reward per action the max says +1.44 for actions worth
# > -0.1, and the error shrinks with more samples but does not vanish; the double estimate is
# > -0.1 within sampling noise. Here all ten actions are equally good, so it cannot err low.
#
# ## The book's world: `MaximizationBias-v0`
#
# Sutton & Barto's Example 6.7, registered as a Gymnasium world when `qlearn_helpers` is
# imported. Each episode starts in A. *Right* ends it at once with reward 0. *Left* leads to B
# (reward 0), where each of 10 actions ends the episode with a reward drawn from a normal
# distribution of mean -0.1 and variance 1. Left is worse on average, so the best policy goes
# right; with $\varepsilon = 0.1$ and A's two actions, it still goes left 5 % of the time by
# exploring. The exact values (value iteration on the world's mean rewards, $\gamma = 1$):

# %%
# NBVAL_CHECK_OUTPUT
env = make_env("MaximizationBias-v0")
Q_star, _ = value_iteration(env, 1.0)
print(f"Q*(A, left) = {Q_star[0, 0]:.2f}, Q*(A, right) = {Q_star[0, 1]:.2f}, "
      f"every Q*(B, b) = {Q_star[1, 0]:.2f}")
print("actions offered in A, B, end:", transition_table(env).available_actions.tolist())

# %% [markdown]
# ## Double Q-learning: two tables, each graded by the other
#
# [Double Q-learning](glossary.ipynb#double-q-learning) (van Hasselt, 2010) applies the double
# estimator to the target. It keeps two tables. At every step a fair coin picks the one that
# learns, $Q_A$; it picks the next action, and the other table $Q_B$ values it:
#
# $$Q_A(s, a) \leftarrow Q_A(s, a) + \alpha\,\big(r + \gamma\, Q_B\big(s', \arg\max_{a'} Q_A(s', a')\big) - Q_A(s, a)\big)$$
#
# (no future term after a terminal transition). The agent acts epsilon-greedily on
# $Q_A + Q_B$, and its greedy policy reads their mean. The package's rule, which exercise 10
# asks you to write:

# %%
print(inspect.getsource(double_q_learning_update))

# %% [markdown]
# ## Figure 6.5, over the book's 10,000 runs
#
# The book's settings (`BOOK_MAX_BIAS`): $\varepsilon = 0.1$ fixed, $\alpha = 0.1$,
# $\gamma = 1$, 300 episodes, all values starting at 0. `maximization_bias` trains 10,000
# independent runs of each algorithm with `train_many`, in lockstep; an episode of two steps
# went left. Its caption says ties in epsilon-greedy choices were broken at random, so we
# break them at random too (`ties="random"`).

# %%
print(BOOK_MAX_BIAS)
start = time.perf_counter()
book = maximization_bias(n_runs=10_000, ties="random", seed=0)
print(f"2 algorithms x 10,000 runs x 300 episodes in {time.perf_counter() - start:.1f} s")

# %%
episodes = np.arange(1, BOOK_MAX_BIAS.n_training_episodes + 1)
labels = {"q_learning": "Q-learning", "double_q_learning": "Double Q-learning"}
fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
for alg, result in book.items():
    ax.plot(episodes, 100 * left_share(result), label=labels[alg])
ax.axhline(5, color="black", ls="--", lw=1, label="optimal: 5 % (exploring only)")
ax.set(xlabel="episode", ylabel="% left actions from A", ylim=(0, 100), xlim=(1, 300),
       title="MaximizationBias-v0, 10,000 runs, ties broken at random (Sutton & Barto, Figure 6.5)")
ax.grid(alpha=0.3)
ax.legend()
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print("share of runs going left from A, ties broken at random")
for alg, result in book.items():
    share = left_share(result)
    print(f"{labels[alg]:18}", "  ".join(f"episode {e}: {share[e - 1]:.3f}" for e in (1, 10, 50, 300)),
          f"  highest: {share.max():.3f} at episode {share.argmax() + 1}")

# %% [markdown]
# The shape is the book's. Both start at 50 %: every value is 0, so A's two actions tie and a
# coin decides. Q-learning then goes left far more often than it should, peaking at 94 % at
# episode 23, and after 300 episodes it still goes left about 12 % of the time, more than
# twice the optimal 5 %. Double Q-learning drops towards 5 % much sooner (14 % at episode
# 50, 7 % at 300). (An independent from-scratch simulation in the
# tests, [`tests/references.py`](https://github.com/qlearn-course/qlearn-course/blob/main/tests/references.py) in the course's repository, agrees with these curves.)
#
# Why Q-learning goes left: the first time it reaches B and draws a lucky positive reward, that
# action's value rises above 0, so $\max_b Q(B, b) > 0$, and the next update of $Q(A,
# \text{left})$ carries it back to A, where *left* now looks better than *right* (still 0).
# Untried actions of B stay at 0, which is above their true -0.1 as well: early on the max is
# held up both by lucky draws and by the starting zeros.
#
# ## How the tie-breaking rule changes the start
#
# The package's greedy choice (`np.argmax`) breaks ties towards the **lowest** action. In A,
# left is action 0, so it wins every tie: in episode 1 the greedy choice is left, and the agent
# goes left $0.9 + 0.1 \times \tfrac12 = 95\,\%$ of the time. The same runs with `ties="lowest"`:

# %%
lowest = maximization_bias(n_runs=10_000, ties="lowest", seed=0)
fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
for (alg, result), colour in zip(book.items(), ("C0", "C1")):
    ax.plot(episodes[:40], 100 * left_share(result)[:40], color=colour, label=f"{labels[alg]}, random ties")
    ax.plot(episodes[:40], 100 * left_share(lowest[alg])[:40], color=colour, ls=":",
            label=f"{labels[alg]}, ties to the lowest action (left)")
ax.axhline(5, color="black", ls="--", lw=1, label="optimal: 5 %")
ax.set(xlabel="episode", ylabel="% left actions from A", ylim=(0, 100),
       title="the first 40 episodes under two tie-breaking rules, 10,000 runs each")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print("share of runs going left from A, ties to the lowest action")
for alg, result in lowest.items():
    share = left_share(result)
    print(f"{labels[alg]:18}", "  ".join(f"episode {e}: {share[e - 1]:.3f}" for e in (1, 10, 50, 300)))

# %% [markdown]
# With ties to the lowest action both algorithms start at 95 % left, because of the rule, not
# the bias. The rule changes the first episodes a lot: at episode 10, Q-learning goes left 95 %
# instead of 87 %, Double Q-learning 27 % instead of 46 %. Once ties have become rare the
# curves run together (at episode 300 they differ by less than one percentage point). To
# reproduce the book's figure the rule has to be the book's.
#
# ## The bias, measured
#
# Q-learning's target for $Q(A, \text{left})$ is $\max_b Q(B, b)$; the true value of B's best
# action is -0.1. Double Q-learning's target uses $Q_B(B, \arg\max_b Q_A(B, b))$ instead (we
# average it over both roles of the two tables). Below: both estimates, averaged over 2,000
# runs, after training for 10 to 1,000 episodes (each a fresh set of runs with the book's
# settings and random ties).

# %%
def b_estimates(settings, n_runs=2_000):
    """What each target believes B's best action is worth, as the mean over n_runs runs:
    Q-learning's max_b Q(B, b), and Double Q-learning's Q_B(B, argmax_b Q_A(B, b)) over both roles."""
    q = train_many("MaximizationBias-v0", settings, n_runs, seed=1, ties="random")
    d = train_many("MaximizationBias-v0", settings, n_runs, algorithm="double_q_learning", seed=1,
                   ties="random")
    a, b, runs = d.tables[0][:, 1, :], d.tables[1][:, 1, :], np.arange(n_runs)
    double = (b[runs, a.argmax(axis=1)] + a[runs, b.argmax(axis=1)]) / 2
    return {"q_learning": q.Qtables[:, 1, :].max(axis=1).mean(), "double_q_learning": double.mean()}


checkpoints = [10, 30, 100, 300, 1_000]
estimates = {"q_learning": [], "double_q_learning": []}
for n in checkpoints:
    for alg, value in b_estimates(BOOK_MAX_BIAS.replace(n_training_episodes=n)).items():
        estimates[alg].append(value)

fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
ax.semilogx(checkpoints, estimates["q_learning"], marker="o", label="Q-learning: max_b Q(B, b)")
ax.semilogx(checkpoints, estimates["double_q_learning"], marker="o",
            label="Double Q-learning: Q_B(B, argmax_b Q_A(B, b))")
ax.axhline(-0.1, color="black", ls="--", lw=1, label="true value of B's best action: -0.1")
ax.set(xlabel="episodes trained", ylabel="estimate of B's best value (mean of 2,000 runs)",
       title="what each target believes state B is worth")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
print("episodes trained  " + "".join(f"{n:>8}" for n in checkpoints))
for alg, values in estimates.items():
    print(f"{labels[alg]:17} " + "".join(f"{v:8.3f}" for v in values))

# %% [markdown]
# Q-learning's belief about B stays above the truth throughout: after 300 episodes it is still
# above -0.1, and even after 1,000 it has not come down to it. With $\alpha = 0.1$ each value
# averages only its last ten or so rewards, so B's values keep a spread, and the max keeps
# picking the lucky one.
#
# Double Q-learning's estimate starts near 0 (B's values start at 0 and learn only when the
# agent goes left), is at -0.09 after 300 episodes, and after 1,000 is clearly *below* -0.1
# (-0.15). That last part is not the double estimator: with ten equally good actions it cannot
# err low (the theory box). It comes from what the agent chooses to try. An action of B whose
# value dropped by bad luck is rarely tried again, and once B as a whole looks bad the agent
# rarely goes left, so low estimates are left standing while high ones get corrected. Take the
# choice away, and the double estimate no longer drops below the truth. The same 2,000 runs of
# 1,000 episodes, acting at random (epsilon 1), so that what they try no longer depends on their
# values:

# %%
# NBVAL_CHECK_OUTPUT
at_random = b_estimates(BOOK_MAX_BIAS.replace(n_training_episodes=1_000, max_epsilon=1.0,
                                              min_epsilon=1.0))
for alg, value in at_random.items():
    print(f"{labels[alg] + ',':18} acting at random for 1,000 episodes: {value:6.3f} (true value: -0.1)")

# %% [markdown]
# Acting at random, Double Q-learning's estimate is -0.09, still coming down to -0.1 from the
# starting zeros, and Q-learning's max is +0.25. So the same effect also pulls
# Q-learning's estimate down when the agent chooses (to -0.06 after 1,000 episodes above): part
# of its bias is hidden, not gone.
#
# ## Double Q-learning on the cliff
#
# The cliff's rewards have no noise, but a learner's estimates are still noisy while they
# learn. Chapter 7's experiment (`BOOK_CLIFF`: $\varepsilon = 0.1$, $\alpha = 0.5$, 500
# episodes), now Q-learning against Double Q-learning, 100 runs each:

# %%
cliff = compare_algorithms("CliffWalking-v1", BOOK_CLIFF, n_runs=100,
                           algorithms=("q_learning", "double_q_learning"), seed=0)
fig, ax = plt.subplots(figsize=(9, 4.5), layout="constrained")
plot_learning_curves(ax, {labels[alg]: r.episode_returns for alg, r in cliff.items()}, smooth=10,
                     ylim=(-150, 0))
ax.set_title("CliffWalking, epsilon = 0.1, alpha = 0.5: reward collected while learning")
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
Q_cliff, _ = value_iteration(make_env("CliffWalking-v1"), 1.0)
edge = np.arange(25, 35)  # row 2, columns 1-10: the cells just above the cliff, where "down" falls


def report(results):
    """The runs' greedy returns, and how their values of the edge compare with the exact ones."""
    for alg, r in results.items():
        greedy = evaluate_many("CliffWalking-v1", r.Qtables, 1, 100)[:, 0]
        returns, counts = np.unique(greedy, return_counts=True)
        print(f"{labels[alg]:18} greedy returns: " + ", ".join(f"{int(v)}: {c} runs" for v, c in
                                                             zip(returns, counts)))
        below = (r.Qtables[:, edge, 1] - Q_cliff[edge, 1]).mean()
        print(f"{'':18} value of 'right' along the edge, learned minus exact: {below:.1f} on average")
        if len(r.tables) == 2:  # Double Q-learning: does a table still rank the fall first?
            fall_first = np.mean([table[:, edge].argmax(axis=2) == 2 for table in r.tables])
            never_tried = np.mean([table[:, edge, 2] == 0 for table in r.tables])
            print(f"{'':18} edge cells where a table ranks the fall first: {fall_first:.0%} "
                  f"(there it has never tried the fall, still at 0: {never_tried:.0%})")


report(cliff)

# %% [markdown]
# On the cliff it is Double Q-learning that is wrong, and wrong **low**. Q-learning's runs all
# learned the 13-step path along the edge, with the edge's values equal to the exact ones.
# Double Q-learning's values of moving right along the edge are far below the truth (by about
# 69 on average), so most of its runs keep away from the cliff: 91 of the 100 take a 17-step
# path that climbs to the top row, 4 a 15-step path one row up from the edge, and 2 loop.
# Staying away from the edge also spares it the falls while it explores, so it collects more
# reward per training episode than Q-learning (about -25 against -50 in the curves above), as
# SARSA did in chapter 7, for another reason. It also learns more slowly at first: each table is updated on only half the
# steps (its curve starts lower).
#
# Why so low? Double Q-learning's target is one table's value of the *other* table's favourite
# next move. On the edge, a table that has tried the fall only once or twice there, or never
# (its value still the starting 0), can still rank the fall first. The other table knows that
# the fall costs about -100 and hands that value back as the target, so moving right along the
# edge looks terrible. After 500 episodes a table still ranks the fall first in about one edge
# cell in five (21 %), most of them (15 %) cells where it has never tried it. Once the agent
# keeps away from the edge, with $\varepsilon = 0.1$ it rarely comes back to correct them.
# This is the algorithm with these settings, not a bug: in the tests, the package's Double
# Q-learning matches an independent implementation number for number
# ([`tests/references.py`](https://github.com/qlearn-course/qlearn-course/blob/main/tests/references.py)).
# Give both tables many random moves at the start, so that each learns the fall in every edge
# cell before the agent settles, and the short path comes back. The same runs with epsilon
# starting at 1 and decaying (0.01 an episode) to the same 0.1:

# %%
# NBVAL_CHECK_OUTPUT
report(compare_algorithms("CliffWalking-v1", BOOK_CLIFF.replace(max_epsilon=1.0, decay_rate=0.01),
                          n_runs=100, algorithms=("q_learning", "double_q_learning"), seed=0))

# %% [markdown]
# With a long random start, 81 of the 100 Double Q-learning runs take the 13-step path, the
# edge's values are within about 1 of the exact ones, and no table ranks the fall first.
#
# Double Q-learning is the cure for *over*estimation. Where the noise is in the rewards (state
# B), it removes a real bias; where there is none (the cliff), it can add one of its own.
#
# ## From tables to networks: Double DQN
#
# [DQN](glossary.ipynb#dqn) (Mnih et al., "Human-level control through deep reinforcement
# learning", *Nature*, 2015) is Q-learning with a neural network in place of the table
# (chapter 12 says why a table stops working). Its target uses a second copy of the network,
# the *target network* $Q^-$, which is held fixed and refreshed from the first only every so
# many updates:
#
# $$\text{DQN:}\quad r + \gamma \max_{a'} Q^-(s', a') \qquad\qquad \text{Double DQN:}\quad r + \gamma\, Q^-\big(s', \arg\max_{a'} Q(s', a')\big)$$
#
# The max over noisy network outputs overestimates exactly as the max over B's table entries
# did. [Double DQN](glossary.ipynb#double-dqn) (van Hasselt, Guez and Silver, 2016) is this
# chapter's idea with the two networks DQN already has: the online network $Q$ **picks** the
# action, the target network $Q^-$ **values** it. They report that it reduces the
# overestimates DQN makes on Atari games, and that it scores much better on several of them.
#
# ## Recap
#
# - The max of noisy estimates is too high on average: maximization bias.
# - Q-learning's target takes such a max, so on Example 6.7 it goes left far more than 5 %.
# - Double Q-learning picks with one table and values with the other; it removes the upward
#   bias but can err low: on the cliff's edge, a fall one table has barely tried is valued by
#   the other.
# - What an agent chooses to try biases its estimates too: a value that dropped by bad luck is
#   rarely tried again, so it stays low.
# - Figure 6.5 needs the book's random tie-breaking; ties to the lowest action start both
#   curves at 95 % left.
# - Double DQN is the same idea with an online and a target network.
#
# ## Try this
#
# 1. Run `maximization_bias` with `BOOK_MAX_BIAS.replace(initial_value=-0.1)` (pass it as
#    `config=`). Look at Q-learning's early peak: how much of it came from the zeros of untried
#    actions, and how much is left from the noise alone? (The peak is gone: the curve starts at
#    50 % and is at 19 % by episode 10. Yet at episode 300 it still goes left about 14 % of the
#    time: that part is the noise.)
# 2. Make B's rewards certain: `train_many("MaximizationBias-v0", BOOK_MAX_BIAS, 2_000,
#    ties="random", std=0.0)`, then the same with `algorithm="double_q_learning"`. Look at
#    `left_share` of each: without noise, is there any bias left? (Both algorithms are at the optimal 5 % by episode 50. Before that they go left
#    up to about half the time, while B's untried actions keep their starting 0.)
# 3. On the cliff, give Double Q-learning a smaller step and more time:
#    `report(compare_algorithms("CliffWalking-v1", BOOK_CLIFF.replace(learning_rate=0.1,
#    n_training_episodes=2_000), 100, ("q_learning", "double_q_learning"), seed=0))`. Look at
#    the edge's error (about -7 instead of -69) and at the paths: only 8 runs take the 13-step
#    path. A small error along the whole edge is enough, because that path is only 4 steps
#    shorter than the 17-step one.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("10_double_q_learning")

# %% [markdown]
# <!-- answer key of quiz 10_double_q_learning: written from qlearn_helpers/grading/quizzes/10_double_q_learning.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. In Example 6.7, left from A is worth -0.1 and right 0. Why does Q-learning go left far more often than the 5 % that exploring explains?**
#
# - (a) Its target for left is the max over B's noisy estimates, which is above -0.1 on average and often above 0.
# - (b) Left really is better early on.
# - (c) Epsilon 0.1 is too large.
#
# <details><summary>Answer</summary>
#
# **(a) Its target for left is the max over B's noisy estimates, which is above -0.1 on average and often above 0.** The max picks whichever of B's values came out luckiest, so left looks better than right.
#
# - Not (b): Every reward in B has mean -0.1 from the first episode on; only the estimates look better.
# - Not (c): Exploring explains exactly 5 % left; the rest comes from the estimates.
#
# </details>
#
# **2. What does Double Q-learning change in Q-learning's target?**
#
# - (a) It takes the max of the mean of the two tables.
# - (b) It takes the min instead of the max.
# - (c) One table picks the best next action, the other table says what it is worth.
#
# <details><summary>Answer</summary>
#
# **(c) One table picks the best next action, the other table says what it is worth.** The table that values the action knows nothing of the noise that made it look best.
#
# - Not (a): That is one noisy estimate again: the noise that picks the action also grades it.
# - Not (b): That would err low at every step; Double Q-learning still picks by argmax.
#
# </details>
#
# **3. With ties broken towards the lowest action (left is 0), what share of runs goes left in episode 1?**
#
# - (a) 5 %.
# - (b) 95 %: the tie makes left the greedy choice (90 %), plus half of the 10 % random moves.
# - (c) 50 %.
#
# <details><summary>Answer</summary>
#
# **(b) 95 %: the tie makes left the greedy choice (90 %), plus half of the 10 % random moves.** On a fresh table every value is 0, so the tie rule decides the greedy choice.
#
# - Not (a): That is what the optimal policy does; on a fresh table nothing is learned yet.
# - Not (c): That is the book's rule: ties broken at random, so a coin decides.
#
# </details>
#
# **4. In Double DQN, which network picks the next action and which one values it?**
#
# - (a) The online network picks it (argmax); the target network values it.
# - (b) The target network both picks and values it.
# - (c) Each of two online networks picks and values its own action.
#
# <details><summary>Answer</summary>
#
# **(a) The online network picks it (argmax); the target network values it.** It reuses the two networks DQN already has as the two estimates.
#
# - Not (b): That is DQN's own target, max over the target network, with its upward bias.
# - Not (c): Picking and valuing with the same estimate is what causes the bias.
#
# </details>
#
# **5. On the cliff, Double Q-learning's runs mostly took a path away from the edge. Why?**
#
# - (a) The path along the edge is not the shortest.
# - (b) Double Q-learning is on-policy, like SARSA.
# - (c) Its values for moving along the edge came out far below the exact ones, so the greedy choice avoids the edge.
#
# <details><summary>Answer</summary>
#
# **(c) Its values for moving along the edge came out far below the exact ones, so the greedy choice avoids the edge.** The double estimate can err low: where one table still ranks the fall first, the other values it at about -100. The lesson compares the learned values with the exact ones.
#
# - Not (a): It is: 13 steps, the best possible.
# - Not (b): Its target does not use the action taken next: it is off-policy, like Q-learning.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 10 — the Double Q-learning update](../exercises/10_double_q_learning.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/10_double_q_learning.ipynb))
# and write `double_q_learning_update`; its checker tells you what to fix, and then your rule
# trains on the book's world. A worked version is in `solutions/`, for afterwards.
#
# **Next:** [Chapter 11 — The capstone](11_capstone.ipynb): your own choices on two harder
# worlds, graded against the best possible.
