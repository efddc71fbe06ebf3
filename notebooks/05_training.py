# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/05_training.ipynb)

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
# # Chapter 5 — The update rule and the training loop
#
# **In this chapter you will**
# - Build the temporal-difference (TD) target and error of Q-learning.
# - Work one update by hand, on real numbers, and check it against the code.
# - See that only `terminated` drops the future: a `truncated` step still bootstraps.
# - Meet the Bellman optimality equation, which value iteration solves exactly.
# - Read the package's training loop, run it, and compare it with the one you write.

# %%
import inspect

import numpy as np
from gymnasium.wrappers import TimeLimit

from qlearn_helpers import Config, initialize_q_table, make_env, q_learning_update, train, transition_table
from qlearn_helpers.course.oracle import bellman_q, value_iteration

# %% [markdown]
# ## Learning from one step
#
# The agent is in state $s$, takes action $a$, receives reward $r$ and lands in $s'$. What was
# that move worth? The reward it just got, plus the best it can expect from $s'$ on,
# [*discounted*](glossary.ipynb#discount) by $\gamma$. That is the
# [**TD target**](glossary.ipynb#td-target):
#
# $$\text{target} = r + \gamma \max_{a'} Q(s', a')$$
#
# Using the table's own estimate of $s'$ inside the target is called
# [*bootstrapping*](glossary.ipynb#bootstrapping). If the step ends the episode (`terminated`),
# there is no future: the target is just $r$.
#
# The [**TD error**](glossary.ipynb#td-error) is how far the current estimate is from that
# target, and the update moves the estimate a fraction $\alpha$ (the
# [*step size*](glossary.ipynb#step-size), or learning rate) of the way:
#
# $$\delta = \text{target} - Q(s, a), \qquad Q(s, a) \leftarrow Q(s, a) + \alpha\,\delta$$
#
# A positive $\delta$ raises $Q(s, a)$ (the move was better than thought), a negative one
# lowers it. `q_learning_update` builds the target, applies the step and returns $\delta$:

# %%
print(inspect.getsource(q_learning_update))

# %% [markdown]
# ## One update by hand
#
# Take the article's values, $\alpha = 0.7$ and $\gamma = 0.95$. Suppose the agent stands on
# the start (36), where $Q(36, \text{up}) = -2$, goes up ($r = -1$) and lands on state 24,
# whose row is $[-1, -2, -0.5, -3]$:
#
# - target $= -1 + 0.95 \times \max(-1, -2, -0.5, -3) = -1 + 0.95 \times (-0.5) = -1.475$
# - TD error $\delta = -1.475 - (-2) = 0.525$
# - new $Q(36, \text{up}) = -2 + 0.7 \times 0.525 = -1.6325$

# %%
# NBVAL_CHECK_OUTPUT
Qtable = initialize_q_table(48, 4)
Qtable[36, 0] = -2.0
Qtable[24] = [-1.0, -2.0, -0.5, -3.0]
td_error = q_learning_update(Qtable, state=36, action=0, reward=-1, new_state=24, terminated=False,
                             learning_rate=0.7, discount_factor=0.95)
print(f"TD error {td_error:.4f}, new Q(36, up) = {Qtable[36, 0]:.4f}")

# %% [markdown]
# ## When the future is dropped: `terminated`, not `truncated`
#
# Take state 35, just above the goal, and the move *down* into the goal (action 2). The step
# is `terminated`, so whatever is stored for the goal's row must not count. We put nonsense
# there and compute the target from the update's own result, $\text{target} = Q_{\text{old}} + \delta$:

# %%
# NBVAL_CHECK_OUTPUT
Qtable[47] = 5.0  # nonsense values in the goal's row must not leak into the target
old = Qtable[35, 2]
td_error = q_learning_update(Qtable, 35, 2, -1, 47, True, 0.7, 0.95)
print(f"terminated: target {old + td_error:.4f} = the reward alone, TD error {td_error:.4f}")

# %% [markdown]
# A [*truncated*](glossary.ipynb#truncated) step is different. The time limit cut the episode,
# but the world would have gone on from $s'$, so its value still counts: the target still
# bootstraps. That is why the training loop passes only `terminated` to the update. Here a
# time limit of one step cuts the very first move, *up* from the start:

# %%
# NBVAL_CHECK_OUTPUT
short = TimeLimit(make_env("CliffWalking-v1"), max_episode_steps=1)
state, _ = short.reset(seed=0)
new_state, reward, terminated, truncated, _ = short.step(0)
print(f"moved {state} -> {new_state}, reward {reward}, terminated={terminated}, truncated={truncated}")
Qtable = initialize_q_table(48, 4)
Qtable[24] = [-8.0, -7.0, -9.0, -8.0]
old = Qtable[state, 0]
td_error = q_learning_update(Qtable, state, 0, reward, new_state, terminated, 0.7, 0.95)
print(f"target {old + td_error:.2f}; by hand, -1 + 0.95 * max Q(24) = {-1 + 0.95 * Qtable[24].max():.2f}")

# %% [markdown]
# Had we dropped the future here, the agent would learn that going up from the start is worth
# just -1, as if the world ended on state 24: a lie told by the time limit, not by the world.
#
# > **Theory: the [Bellman optimality equation](glossary.ipynb#bellman-optimality)** (Sutton & Barto, 2018, §3.6, eq. 3.20; value
# > iteration §4.4)
# >
# > The [best values](glossary.ipynb#optimal-values) $Q^*$ satisfy, for every state and action,
# >
# > $$Q^*(s, a) = \sum_{s'} p(s' \mid s, a)\,\big[r + \gamma \max_{a'} Q^*(s', a')\big],$$
# >
# > with no future term after a terminal transition.
# >
# > *Intuition:* a move is worth what it pays now plus the best you can do from where it lands.
# >
# > Q-learning's target is the bracket for **one** sampled $s'$. When the model $p$ is known, as
# > it is for every toy-text world (`env.unwrapped.P`), we can apply the whole right-hand side to
# > a table again and again until nothing moves. That is [**value iteration**](glossary.ipynb#value-iteration), the course's
# > oracle `value_iteration` (the exact answer the lessons compare with); `bellman_q` is the right-hand side:

# %%
print(inspect.getsource(bellman_q))

# %%
# NBVAL_CHECK_OUTPUT
env = make_env("CliffWalking-v1")
Q_star, V_star = value_iteration(env, 0.95)
residual = np.abs(bellman_q(transition_table(env), V_star, 0.95) - Q_star).max()
print(f"Q*(36, up) = {Q_star[36, 0]:.4f}; one Q-learning target from Q*: "
      f"-1 + 0.95 * max Q*(24) = {-1 + 0.95 * Q_star[24].max():.4f}")
print("largest change when the equation is applied once more:", "below 1e-9" if residual < 1e-9 else residual)

# %% [markdown]
# On this deterministic cliff one sampled $s'$ is the whole sum, so a Q-learning target taken
# from $Q^*$ gives $Q^*$ back: $Q^*$ is a fixed point of the update, and chapter 7 watches
# training reach it.
#
# ## The training loop
#
# Training repeats that update at every step of many episodes:
#
# 1. at the start of each episode, compute epsilon with `decay_epsilon` and reset the world;
# 2. choose an action epsilon-greedily, step, update $Q(s, a)$, move on to $s'$;
# 3. stop the episode when it is `terminated` or `truncated` (after `max_steps`).
#
# Here is the package's `train`, the [Q-learning](glossary.ipynb#q-learning) loop the rest of
# the course uses. Its [*hyperparameters*](glossary.ipynb#hyperparameter) come in a `Config`:

# %%
print(inspect.getsource(train))

# %% [markdown]
# It does the same Q-learning steps as the loop you write in exercise 5, with these
# differences:
#
# - **The step cap.** It wraps the world in a `TimeLimit` of `max_steps`, so a long episode ends
#   as `truncated` and `while not (terminated or truncated)` stops it. Your loop counts
#   `for step in range(max_steps)` and breaks on `terminated or truncated`: the same episodes.
# - **The next action.** `learn` (made by the algorithm's `learner`) returns the TD error *and*
#   the next action, chosen epsilon-greedily in $s'$. Q-learning's update does not use it, but
#   SARSA (chapter 7) must know its next action before it can update, and one loop serves every
#   algorithm of the course. It also draws an action for the state an episode ends in, which
#   is never taken, so with the same seed your loop and `train` draw different random numbers
#   from the second episode on and learn slightly different tables.
# - **Bookkeeping.** Gymnasium's `RecordEpisodeStatistics` adds up each episode's reward and
#   length; the loop keeps every TD error and every episode's epsilon, shows a progress bar,
#   and keeps what was learned if you press Ctrl-C. It also honours `initial_value`.
#
# Let's run it. While it runs, a progress bar counts the episodes per second; once it is done
# the cell replaces the bar with a summary (a saved bar would show its first state, "0%").

# %%
from IPython.display import clear_output

env = make_env("CliffWalking-v1")
config = Config(n_training_episodes=1_000)  # the article's values, fewer episodes
result = train(env, config)
clear_output(wait=True)  # the bar gives way to the next line
print(f"trained {len(result.episode_returns)} episodes, {len(result.training_error)} steps")

# %% [markdown]
# The result keeps the table and the statistics of every episode:

# %%
# NBVAL_CHECK_OUTPUT
print("first 5 episode lengths:", result.episode_lengths[:5])
print("first 5 episode rewards:", result.episode_returns[:5])
print("last 5 episode rewards: ", result.episode_returns[-5:])
print("epsilon at the end:", round(result.epsilons[-1], 3))

# %% [markdown]
# Early episodes run the full 99 steps and fall into the cliff again and again: -693 is 99
# steps with 6 falls, $-93 - 6 \times 100$. By the end the agent still explores (epsilon is
# about 0.6), so training rewards stay noisy — chapter 6
# judges the *greedy* policy instead. Training is repeatable: the same [`seed`](glossary.ipynb#seed) gives the same
# table.

# %%
# NBVAL_CHECK_OUTPUT
again = train(env, config, progress=False)
print("same seed, same table:", np.array_equal(result.Qtable, again.Qtable))

# %% [markdown]
# ## Recap
#
# $$Q(s, a) \leftarrow Q(s, a) + \alpha\,\big(r + \gamma \max_{a'} Q(s', a') - Q(s, a)\big)$$
#
# with the future term dropped when the step is `terminated` — and only then: a `truncated`
# step still bootstraps. The target is a one-sample Bellman optimality equation; value
# iteration solves that equation exactly when the model is known.
#
# ## Try this
#
# 1. In the truncated cell, pass `terminated=True` instead. Look for the target becoming -1:
#    the mistake the loop avoids.
# 2. Train with `Config(n_training_episodes=300, learning_rate=0.1)` and compare its
#    `Qtable[36]` with `Q_star[36]` (and with chapter 2's -9.24, the same 300 episodes at
#    $\alpha = 0.7$). Look for *up* at about -6.6: a smaller step size moves each value less per
#    update, so after the same episodes it is further from $Q^*$. Then try 1,000 episodes: look
#    for both step sizes giving -9.73, the exact value, to two decimals.
# 3. Run `Q_one, V_one = value_iteration(env, 1.0)` and print `V_one[36]`. Look for -13: without
#    discount the value is the plain sum of the 13 rewards.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("05_training")

# %% [markdown]
# <!-- answer key of quiz 05_training: written from qlearn_helpers/grading/quizzes/05_training.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. Q(s, a) = -2, the step gives r = -1 and max Q(s', .) = -0.5, with gamma = 0.95 and alpha = 0.7. What is the TD error?**
#
# - (a) -1 + 0.95 * (-0.5) - (-2) = 0.525.
# - (b) -1.475.
# - (c) 0.3675.
#
# <details><summary>Answer</summary>
#
# **(a) -1 + 0.95 * (-0.5) - (-2) = 0.525.** Target -1.475 minus the old estimate -2.
#
# - Not (b): That is the target; the error is the target minus the old value.
# - Not (c): That is alpha times the error: how far the value moves, 0.7 * 0.525.
#
# </details>
#
# **2. An episode is truncated by `max_steps`. What does the last update's target use?**
#
# - (a) r alone, as at the goal.
# - (b) No update is made on that step.
# - (c) r + gamma * max Q(s', .): truncated still bootstraps.
#
# <details><summary>Answer</summary>
#
# **(c) r + gamma * max Q(s', .): truncated still bootstraps.** The world would go on from s', so its value still counts; only `terminated` drops it.
#
# - Not (a): That would teach the agent that the state where time ran out ends the world.
# - Not (b): The step happened and is learned from like any other.
#
# </details>
#
# **3. What does value iteration compute on the cliff?**
#
# - (a) The reward of the greedy path.
# - (b) The exact Q*, by applying the Bellman optimality equation with the known model until nothing moves.
# - (c) A Q-table trained by many episodes.
#
# <details><summary>Answer</summary>
#
# **(b) The exact Q*, by applying the Bellman optimality equation with the known model until nothing moves.** It uses env.unwrapped.P, so it needs no sampling; Q-learning estimates the same Q* from steps.
#
# - Not (a): That is greedy_return; value iteration gives the values.
# - Not (c): It never plays an episode: it sweeps the model.
#
# </details>
#
# **4. How does the package's `train` differ from the loop you write in the exercise?**
#
# - (a) It chooses the next action inside its learner (so SARSA can reuse it) and records statistics, TD errors and epsilons.
# - (b) It uses a different update rule.
# - (c) It does not cap episodes.
#
# <details><summary>Answer</summary>
#
# **(a) It chooses the next action inside its learner (so SARSA can reuse it) and records statistics, TD errors and epsilons.** Both do the same Q-learning steps; train adds bookkeeping and the other algorithms.
#
# - Not (b): It calls the same q_learning_update.
# - Not (c): It caps them with a TimeLimit wrapper of max_steps.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 5 — the update rule and the training loop](../exercises/05_training.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/05_training.ipynb))
# and write `q_learning_update` and the training loop; the checkers watch what your loop does
# and say what to fix. Worked versions are in `solutions/`, for afterwards.
#
# **Next:** [Chapter 6 — Evaluation, plots and Weights & Biases](06_evaluation.ipynb): how good
# is the learned policy?
