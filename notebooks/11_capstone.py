# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/11_capstone.ipynb)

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
# # Chapter 11 — The capstone: on your own, graded against the best possible
#
# **In this chapter you will**
# - Meet the capstone's two worlds, the slippery 8 × 8 FrozenLake and Taxi, and what the best possible is on each.
# - Learn how your policy is graded: its exact expected return as a share of the best any policy can do within the step cap.
# - See why Taxi's share is measured from a floor, and not from zero or from a random policy.
# - Read the grade of a first attempt, with what held it back, and see what the graders' hidden test adds.
# - Put your result on a class leaderboard in Weights & Biases, offline until you choose otherwise.

# %%
import time

from qlearn_helpers import make_env, train
from qlearn_helpers.course.oracle import (
    best_return,
    greedy_return,
    random_return,
    timeout_share,
    value_iteration,
)
from qlearn_helpers.grading.capstone import (
    CAPSTONE_WORLDS,
    PASS_SHARE,
    SCORE,
    grade_capstone,
    log_capstone,
    percent,
    share_of_best,
)
from qlearn_helpers.worlds import WORLDS

# %% [markdown]
# ## Two harder worlds
#
# - **FrozenLake8x8-v1**, slippery as it comes: 64 cells, the goal in the far corner, ten holes,
#   and every move goes where you meant only a third of the time (chapter 8's 4 × 4 lake,
#   bigger). Reward 1 at the goal, 0 everywhere else.
# - **Taxi** (chapter 8): 500 states, -1 a step, +20 for a delivery, -10 for a wrong pick-up
#   or drop-off.
#
# Both stop an episode after 200 steps (their own time limit), and every grade counts at most
# those 200 steps.

# %%
# NBVAL_CHECK_OUTPUT
lake = make_env("FrozenLake8x8-v1", render_mode="ansi")
lake.reset(seed=0)
print(lake.render().replace("\x1b[41m", "").replace("\x1b[0m", ""))  # S start, F ice, H hole, G goal
for world in CAPSTONE_WORLDS.values():
    env = make_env(world.env_id)
    print(f"{world.name:14} {world.env_id:17} states {env.observation_space.n:3}  actions "
          f"{env.action_space.n}  step cap {env.spec.max_episode_steps}  reward_threshold "
          f"{env.spec.reward_threshold}")

# %% [markdown]
# ## The best possible, exactly
#
# The worlds are small and their models are known, so the best is not a guess. `best_return`
# works backwards over the steps left, the way value iteration does (chapter 5), but with the
# clock in it: $V_k(s) = \max_a \sum_{s'} p(s' \mid s, a)\,[r + V_{k-1}(s')]$, $V_0 = 0$, up
# to $k = 200$. $V_{200}$ at the start is the most any policy can expect within 200 steps
# (without discount, as the grade counts it), even a policy that looks at the clock.
#
# A Q-table cannot look at the clock: its greedy policy does the same in a cell at step 3 and
# at step 190. So we also ask what the *exact* optimal table for a discount $\gamma$ (value
# iteration) reaches, with `greedy_return` (chapters 3 and 8): a perfectly learned table with that
# discount can do no better.

# %%
# NBVAL_CHECK_OUTPUT
best = {name: best_return(make_env(w.env_id), w.max_steps) for name, w in CAPSTONE_WORLDS.items()}
for name, world in CAPSTONE_WORLDS.items():
    env = make_env(world.env_id)
    print(f"{name}: the best possible within {world.max_steps} steps is {best[name]:.4f}")
    for gamma in (0.9, 0.95, 0.99, 0.995, 0.997, 1.0):
        Q_gamma = value_iteration(env, gamma)[0]
        table = greedy_return(env, Q_gamma, world.max_steps)
        print(f"   exact optimal table for discount {gamma:<5}: {table:8.4f}  "
              f"= {percent(share_of_best(table, world, best[name])):>7} of the best possible; runs out "
              f"the clock in {percent(timeout_share(env, Q_gamma, world.max_steps)):>6} of episodes")

# %% [markdown]
# On Taxi every discount gives the best possible: trips are short, and the shortest one is
# best whatever the discount. On the lake the discount matters a great deal. A discount below
# 1 makes a success that comes later worth less, so the policy it defines takes faster, riskier
# routes past the holes: 0.95 reaches only 80.8 %. Slightly below 1 is best here, 0.995
# (97.8 %), even better than 1 itself (96.9 %), which is content to be slow and so more often
# runs out the 200 steps. (Shares are rounded down, so only the best itself shows 100.0 %.)
# No table we know of gets past about 98 %: that is the price of not seeing the clock. Note
# `reward_threshold`, 0.85 on the lake: the best possible is above it, but not by much.
#
# > **Theory: why the grade uses the exact return** (chapter 8)
# >
# > A sampled mean over 1,000 episodes still wanders by about ±0.02 on the lake (a 95 %
# > interval), more than the difference between a good table and a very good one. The exact
# > expected return of your greedy policy, `greedy_return`, has no sampling noise at all, so
# > the grade uses it; the sampled estimate on fixed seeds stands beside it as a check that
# > the two agree.
#
# ## A share that means something on both worlds
#
# The grade is a [share of the best possible](glossary.ipynb#share-of-best), measured from a
# floor $F$:
#
# $$\text{share} = \frac{G - F}{B - F}$$
#
# with $G$ your greedy policy's exact return and $B$ the best possible. The floor is the
# return of an episode that achieves nothing and runs out the clock: on the lake $F = 0$
# (never reaching the goal), on Taxi $F = -200$ (200 steps at -1, no delivery, no illegal
# move). A share of 0 is "never succeeds", 1 is "as good as any policy can be".
#
# Why not simply $G / B$? On Taxi returns are often negative, and $G / B$ then says nothing
# useful. Why not measure from a random policy, as many benchmarks do? Taxi's random policy is
# dreadful (-771: it tries illegal pick-ups and drop-offs all the time), and against it a
# policy that often fails its passenger still looks excellent. A Taxi table trained too
# briefly shows all three:

# %%
# NBVAL_CHECK_OUTPUT
taxi_world = CAPSTONE_WORLDS["Taxi"]
taxi = make_env(taxi_world.env_id)
brief = WORLDS["Taxi"].config.replace(env_id=taxi_world.env_id, n_training_episodes=600, seed=1)
brief_result = train(taxi, brief, progress=False)
G, B, R = greedy_return(taxi, brief_result.Qtable, 200), best["Taxi"], random_return(taxi, 200)
print(f"after 600 episodes: exact return {G:.2f}, best possible {B:.2f}, random policy {R:.2f}")
print(f"runs out the clock in {percent(timeout_share(taxi, brief_result.Qtable, 200))} of episodes")
print(f"share from the floor -200 (the grade): {percent(share_of_best(G, taxi_world, B)):>8}")
print(f"G / B:                                  {percent(G / B):>8}")
print(f"share from the random policy:           {percent((G - R) / (B - R)):>8}")

# %% [markdown]
# Measured from the random policy, this table would pass comfortably, although in about one
# episode in 13 it never delivers the passenger. $G / B$ calls it -100 %. From the floor
# it gets 92.3 %, short of the pass mark, and the number has a plain meaning: an episode that
# times out scores -200 instead of about +8, so if the other episodes are perfect, the share
# is the share of episodes that do *not* time out. The pass mark of 95 % allows one start in
# twenty to fail. On the lake the floor is 0, so there the share is simply $G / B$.
#
# ## A first attempt, graded
#
# `grade_capstone(result, config)` grades what `train(env, config, algorithm=...)` returned.
# The exercise's `check_capstone(choices)` takes a function that returns your algorithm and
# `Config`, trains with them itself, prints the same report and fails below the pass mark.
# Here is a natural first attempt: chapter 8's settings for the slippery 4 × 4 lake, moved to
# the 8 × 8 one.

# %%
first_try = WORLDS["FrozenLake, slippery"].config.replace(env_id="FrozenLake8x8-v1", max_steps=200)
print(first_try)
start = time.perf_counter()
first_result = train(make_env(first_try.env_id), first_try, progress=False)
seconds = time.perf_counter() - start
steps = int(first_result.episode_lengths.sum())
print(f"trained {steps:,} steps in {seconds:.1f} s: {steps / seconds:,.0f} steps a second")

# %%
# NBVAL_CHECK_OUTPUT
first_grade = grade_capstone(first_result, first_try)
print(first_grade.report())

# %% [markdown]
# Every line of the report comes from this attempt's own numbers. Its greedy policy never
# reaches the goal at all: random exploration on the big lake finds the goal about once in 500
# episodes (the random policy's exact return is the chance of a success, printed below), and
# epsilon had fallen below 0.1 before the agent had found it even once. From then on a table
# of zeros mostly repeats the same move. And even a perfect table with its discount, 0.99,
# would fall short of the pass mark.

# %%
# NBVAL_CHECK_OUTPUT
lake_env = make_env("FrozenLake8x8-v1")
print(f"a random policy reaches the goal within 200 steps with probability "
      f"{random_return(lake_env, 200):.4f}")
print(f"pass mark: {percent(PASS_SHARE)} of the best possible")

# %% [markdown]
# The same report for the brief Taxi table above:

# %%
# NBVAL_CHECK_OUTPUT
brief_grade = grade_capstone(brief_result, brief)
print(brief_grade.report())

# %% [markdown]
# ## The graders' hidden test
#
# `check_capstone(choices)` grades the table your choices train, on the evaluation seeds
# everyone uses. The graders' copy also runs `check_capstone(choices, seed=1)` and
# `check_capstone(choices, seed=2)`: other evaluation seeds, and each **retrains your choices**
# (your algorithm and your `Config`) twice more with other seeds, with `train_many`. At each
# seed the median of the three shares, yours and the two retrained ones, must reach the pass
# mark too. One unlucky seed does not fail a good recipe,
# and settings that reached the pass mark only by the luck of their seed fail there.
#
# ## What you choose
#
# Everything in a `Config`, and the algorithm. Chapters 3 to 8 measured what each knob does;
# the numbers above say where to look first:
#
# - **the discount**: the table of exact optimal tables above;
# - **exploration**: random moves find the big lake's goal about once in 500 episodes;
#   chapter 3 showed another way to make an agent try things (optimistic starting values);
# - **the step size** on a slippery world, where one slip should not overwrite what many steps
#   taught (chapters 7 and 8);
# - **the number of episodes**, and how long that takes: the first attempt printed how many
#   steps a second `train` runs, and an episode on the lake can take up to 200 of them.
#
# ## A class leaderboard on W&B
#
# `log_capstone([lake_grade, taxi_grade])` (the grades `check_capstone` returns) writes both
# grades as one W&B run. Its summary holds
# `capstone/score`, the mean of the two shares, and each world's share, exact return, sampled
# estimate and interval; its config holds each world's algorithm and hyperparameters. By
# default it runs **offline**: nothing leaves the machine and nothing waits for a login. The
# first attempts above, logged offline:

# %%
summary = log_capstone([first_grade, brief_grade], mode="offline", directory="runs")
print(f"{SCORE} = {summary[SCORE]:.4f}")
print(", ".join(sorted(summary)))

# %% [markdown]
# To share one leaderboard:
#
# 1. The teacher creates a W&B team for the class and a project in it, say `qlearn-capstone`,
#    and invites the learners.
# 2. Each learner runs `wandb login` once (in Colab: adds the W&B API key as a secret named
#    `WANDB_API_KEY`, the key icon in the left bar), then, in the exercise,
#    `log_capstone(grades, mode="online", project="qlearn-capstone", entity="<team>",
#    name="<your name>")`. An offline run can be uploaded later with the `wandb sync ...`
#    line W&B prints, or `wandb sync runs/wandb/offline-run-*`.
# 3. In the project's **Runs** table, open **Columns**, show `capstone/score`, and sort by it:
#    that is the leaderboard. In code: `wandb.Api().runs("<team>/qlearn-capstone",
#    order="-summary_metrics.capstone/score")` lists the runs best first.
#
# ## Recap
#
# - The best possible within the step cap is computed exactly; a Q-table's greedy policy
#   cannot see the clock and tops out a little below it on the lake.
# - The grade is the share of the way from the floor (running out the clock) to the best
#   possible, computed from the exact return; the sampled estimate stands beside it.
# - The report's hints come from your own settings and training curve.
# - The hidden test retrains your choices: design a recipe, not a lucky seed.
#
# ## Try this
#
# 1. Train and grade `first_try.replace(discount_factor=0.997)`, as the first attempt above.
#    Look at the line "a perfectly learned table with your discount": the discount no longer
#    caps you (97.4 %). Yet the grade is still 0.0 %: the other hint, epsilon decayed too fast,
#    still holds.
# 2. Grade the exact optimal table itself (`import dataclasses` first):
#    `grade_capstone(dataclasses.replace(first_result, Qtable=value_iteration(lake_env,
#    0.995)[0]), first_try.replace(discount_factor=0.995))`. Look at its share, 97.8 %: the most
#    a table reaches here. (The hints about training still describe `first_result`'s curve,
#    whose table you swapped out.)
# 3. Train the brief Taxi table for 3,000 episodes instead of 600
#    (`brief.replace(n_training_episodes=3_000)`). Look for the time-outs disappearing from the
#    report, and the grade rising to 99.9 %.
#
# ## Check yourself

# %%
from qlearn_helpers.grading.quiz import quiz

quiz("11_capstone")

# %% [markdown]
# <!-- answer key of quiz 11_capstone: written from qlearn_helpers/grading/quizzes/11_capstone.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. On FrozenLake8x8 the best possible within 200 steps is 0.913, yet no Q-table we know of reaches more than about 98 % of it. Why?**
#
# - (a) The evaluation seeds are unlucky.
# - (b) The best policy may act differently with few steps left; a table's greedy policy does the same in a cell whatever the clock says.
# - (c) Value iteration is inexact on slippery worlds.
#
# <details><summary>Answer</summary>
#
# **(b) The best policy may act differently with few steps left; a table's greedy policy does the same in a cell whatever the clock says.** best_return works backwards over the steps left; a table has one action per cell.
#
# - Not (a): The grade uses the exact return, with no seeds at all.
# - Not (c): It is exact for the model; it works with expected values.
#
# </details>
#
# **2. A Taxi policy runs out the clock on one passenger in ten. Why not measure its share from a random policy?**
#
# - (a) The random policy is so bad (-771) that this policy would still score about 97 %.
# - (b) A random policy has no exact return.
# - (c) Because random policies are not allowed in Taxi.
#
# <details><summary>Answer</summary>
#
# **(a) The random policy is so bad (-771) that this policy would still score about 97 %.** Most of the random policy's loss is illegal moves; against it nearly anything looks good.
#
# - Not (b): It has one: random_return computes it, -771 within 200 steps.
# - Not (c): They are; they just make a poor zero.
#
# </details>
#
# **3. Your discount is 0.95 on FrozenLake8x8. What happens with more training?**
#
# - (a) The grade cannot pass: even the exact optimal table for 0.95 reaches only about 81 %.
# - (b) It passes once the table has converged.
# - (c) Nothing changes the grade but the seed.
#
# <details><summary>Answer</summary>
#
# **(a) The grade cannot pass: even the exact optimal table for 0.95 reaches only about 81 %.** A low discount makes a later success worth little, so its best policy takes risky shortcuts.
#
# - Not (b): Converged to the optimum for 0.95, which is still about 81 % of the best possible.
# - Not (c): The grade is exact: the seed matters only through what the table learned.
#
# </details>
#
# **4. What does the graders' hidden test add to your visible check?**
#
# - (a) It only uses a stricter pass mark.
# - (b) It grades the sampled estimate instead of the exact return.
# - (c) It retrains your algorithm and Config with other seeds, and the median share of your table and the retrained ones must pass too.
#
# <details><summary>Answer</summary>
#
# **(c) It retrains your algorithm and Config with other seeds, and the median share of your table and the retrained ones must pass too.** A table that passed by the luck of its seed fails there; one unlucky retrained seed does not fail a good recipe.
#
# - Not (a): The pass mark is the same; the tables are new.
# - Not (b): It grades the exact return too; the sampled estimate stands beside it.
#
# </details>
#
# **5. Which number does a class sort its W&B leaderboard by?**
#
# - (a) The run summary's `capstone/score`: the mean of the two worlds' shares.
# - (b) The last training episode's reward.
# - (c) The run's creation time.
#
# <details><summary>Answer</summary>
#
# **(a) The run summary's `capstone/score`: the mean of the two worlds' shares.** log_capstone writes it; the Runs table sorts by any summary column.
#
# - Not (b): That includes exploring moves and says little about the policy.
# - Not (c): That is the Runs table's default order, not a score.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 11 — the capstone](../exercises/11_capstone.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/11_capstone.ipynb)):
# choose your algorithm and settings for both worlds, train, and let `check_capstone` grade
# them. A worked version, which passes on both worlds, is in `solutions/`, for afterwards.
#
# **Next:** [Chapter 12 — Where tables end](12_cartpole_bins.ipynb): CartPole's continuous
# states, cut into bins.
