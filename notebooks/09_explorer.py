# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/09_explorer.ipynb)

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
# # Chapter 9 — The explorer
#
# **In this chapter you will**
# - Change every knob of tabular learning and see what it does a moment later.
# - Judge a setting by several runs and the spread between them, not by one lucky run.
# - See how the table's starting value decides whether a greedy learner explores at all.
# - Try the experiments of chapters 3 to 8 on other worlds and with other algorithms.

# %% [markdown]
# [← Chapter 8 — Beyond CliffWalking](08_beyond_cliffwalking.ipynb)
#
# ## What you see
#
# Every change of a control trains a few agents from scratch, each with its own random
# [seed](glossary.ipynb#seed) (`train_many` from chapter 7), [evaluates](glossary.ipynb#evaluation)
# each [greedy](glossary.ipynb#greedy) policy, and redraws the picture:
#
# - **left**: the reward of each training episode, smoothed, as the mean over the runs (line)
#   and the middle half of the runs (band);
# - **right**: the Q-table averaged over the runs. On a grid world the colour of a cell is its
#   best value, the arrow its greedy action; a cell whose actions all still have the same
#   value gets no arrow. Taxi's states are not grid cells, so there you see the whole table;
# - **above the picture** (in the live explorer): the greedy evaluation (100 episodes per
#   run) with a 95 % [confidence interval](glossary.ipynb#confidence-interval) of its mean,
#   and how long retraining and drawing took.
#
# Choosing a world loads the hyperparameters that work there (the table of worlds that
# chapter 8 uses); from then on they are yours to change. The first picture below is the
# starting point drawn once as a plain image, so it shows even where widgets cannot run (on
# GitHub, or in Colab before you run the cell); keep it to compare with. The live explorer is
# under it.

# %%
from IPython.display import display

from qlearn_helpers.course.explorer import Explorer, Settings, retrain
from qlearn_helpers.worlds import WORLDS

explorer = Explorer()
display(explorer.snapshot())
explorer.widget()

# %% [markdown]
# ## Where the table starts
#
# Every cell of the Q-table starts at the same value $Q_0$ (the control *initial Q*; the article
# and `Config` use 0). That value is a guess, and it steers a greedy learner (epsilon 0):
#
# $$Q(s, a) \leftarrow Q(s, a) + \alpha\,\big(r + \gamma \max_{a'} Q(s', a') - Q(s, a)\big)$$
#
# On CliffWalking every step costs −1, so every true value is below 0 and a start at 0 is
# **optimistic**: each action the learner tries drops below the untried ones, so the untried
# ones look better and it tries them next. A start at −100 is **pessimistic**: a step that
# costs −1 lifts the tried action above the untried ones, so the learner keeps repeating it.
# On FrozenLake the only reward is 1 at the goal, so 0 is not optimistic there, while a start
# of 1 is (Sutton & Barto, 2nd ed., 2018, section 2.6, "Optimistic Initial Values").
#
# The cell below trains five greedy runs per row with the explorer's own `retrain`:

# %%
# NBVAL_CHECK_OUTPUT
greedy = dict(max_epsilon=0.0, min_epsilon=0.0, decay_rate=0.0)
for world, start in [("CliffWalking", 0.0), ("CliffWalking", -100.0),
                     ("FrozenLake, not slippery", 0.0), ("FrozenLake, not slippery", 1.0)]:
    config = WORLDS[world].config.replace(initial_value=start, **greedy)
    _, summary = retrain(Settings(world, config=config))
    print(f"{world:25} initial Q {start:7.1f}: greedy evaluation {summary['mean']:6.1f} per episode")

# %% [markdown]
# With epsilon 0 the runs make no random choice at all, so all five agree. On the cliff the
# optimistic start finds the best path (−13) and the pessimistic one never reaches the goal
# within the 99-step cap (−99). On the lake a start at 0 never finds the goal (every value stays
# 0, so the learner keeps taking the first action), and the optimistic start of 1 does.

# %% [markdown]
# ## Recap
#
# - Step size, discount and exploration interact; the right values depend on the world.
# - Where the table starts is a choice too: optimistic values make even a greedy learner explore.
# - Always look at several runs: one run can be lucky or unlucky.
# - Greedy evaluation, not training reward, tells how good the learned policy is.
#

# %% [markdown]
# ## Try this
#
# 1. **Optimism by hand.** CliffWalking, untick *decay epsilon* and set *epsilon start* and
#    *epsilon floor* to 0. Look for the greedy learner still scoring −13. Now set *initial Q* to
#    −100 and look at the arrows and the evaluation: it drops to −99. Then pick *FrozenLake, not
#    slippery*, set epsilon to 0 the same way, and raise *initial Q* from 0 to 1: look for the
#    evaluation going from 0 to 1.
# 2. **Safe or short.** CliffWalking, untick *decay epsilon* and set *epsilon start* to 0.1 (with
#    no decay, epsilon stays at its start). Switch *algorithm* between `q_learning` and `sarsa`:
#    which one collects more reward while learning, and which one has the shorter greedy path?
#    Look at the curve's last episodes (about -42 for Q-learning, -22 for SARSA, with the explorer's settings: not
#    chapter 7's, whose runs end near -50 and -25), at the
#    evaluation (-13 against -17), and at the arrows of the row just above the cliff: right
#    along the edge for Q-learning, up and away from it for SARSA (chapter 7's result).
# 3. **Why discount?** *FrozenLake, not slippery* with *gamma* at 1.0. Look for cells that lose
#    their arrow (their actions are tied) or point away from the goal, and for the evaluation
#    dropping to 0. Why can the table no longer tell a short path from a long one, and which
#    action does a tie pick? (The lowest, *left*: at the start every action is worth 1, and
#    left walks into the wall for ever.)
# 4. **Explore long enough.** *FrozenLake, not slippery* with *decay rate* 0.05: look at the
#    curve, which stays at 0 because no run ever reaches the goal. At 0.01 look for an
#    evaluation between 0 and 1 (0.2: two of the five runs found the goal while training, and
#    one of them learned the way); at the tuned 0.0005 it is 1.

# %% [markdown]
# ## Check yourself
#


# %%
from qlearn_helpers.grading.quiz import quiz

quiz("09_explorer")

# %% [markdown]
# <!-- answer key of quiz 09_explorer: written from qlearn_helpers/grading/quizzes/09_explorer.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. The explorer trains several runs and shows their mean and middle half. Why not one run?**
#
# - (a) One run's result depends on its own random choices; the spread says whether a setting is reliable.
# - (b) One run would be too fast to see.
# - (c) The runs learn from each other.
#
# <details><summary>Answer</summary>
#
# **(a) One run's result depends on its own random choices; the spread says whether a setting is reliable.** A wide band, or runs far from the mean, means the same setting can go either way.
#
# - Not (b): Speed is not the point: one run can be lucky.
# - Not (c): They are independent: each has its own seed and table.
#
# </details>
#
# **2. With epsilon 0 and a table starting at 0, a greedy learner finds the -13 path on CliffWalking. Why?**
#
# - (a) Every true value is negative, so 0 is optimistic: a tried action drops below the untried ones, which the learner then tries.
# - (b) CliffWalking has no randomness, so no exploring is needed.
# - (c) The explorer adds random moves anyway.
#
# <details><summary>Answer</summary>
#
# **(a) Every true value is negative, so 0 is optimistic: a tried action drops below the untried ones, which the learner then tries.** The starting values do the exploring (Sutton & Barto, section 2.6).
#
# - Not (b): A deterministic world still has to be discovered; a start at -100 never finds the goal.
# - Not (c): With epsilon 0 there are none: all runs agree.
#
# </details>
#
# **3. Why is the training-reward curve a poor measure of the learned policy?**
#
# - (a) It is smoothed.
# - (b) It only shows the first run.
# - (c) It includes the random moves of exploration; the greedy evaluation above the picture measures the policy alone.
#
# <details><summary>Answer</summary>
#
# **(c) It includes the random moves of exploration; the greedy evaluation above the picture measures the policy alone.** Training reward is what was earned while exploring, not what was learned.
#
# - Not (a): Smoothing makes it readable; it still counts the exploring moves.
# - Not (b): It is the mean over the runs, with their middle half as a band.
#
# </details>
#
# **4. On FrozenLake, not slippery, gamma 1 makes the greedy evaluation drop to 0. Why?**
#
# - (a) The lake becomes slippery.
# - (b) Without discount and with no step cost, every path to the goal is worth 1: actions tie, and the tie-break can walk into a wall for ever.
# - (c) Gamma 1 makes the values diverge.
#
# <details><summary>Answer</summary>
#
# **(b) Without discount and with no step cost, every path to the goal is worth 1: actions tie, and the tie-break can walk into a wall for ever.** A discount below 1 makes a shorter path worth more, so the values tell paths apart.
#
# - Not (a): Gamma does not change the world, only how the agent values it.
# - Not (c): They stay at most 1: the only reward is 1 at the goal.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# This chapter has no exercise of its own: the explorer *is* the exercise. Pick one question
# from the Try this list, predict the answer before you move a slider, then check it. When
# you want to write code again, chapter 10 adds a fourth algorithm and its exercise.
#
# [← Chapter 8 — Beyond CliffWalking](08_beyond_cliffwalking.ipynb) ·
# **Next:** [Chapter 10 — Double Q-learning →](10_double_q_learning.ipynb)
