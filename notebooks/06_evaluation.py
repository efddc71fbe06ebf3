# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/06_evaluation.ipynb)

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
# # Chapter 6 — Evaluation, plots and Weights & Biases
#
# **In this chapter you will**
# - Evaluate the greedy policy with `evaluate_agent` and reach the best possible mean, -13.
# - Read the three moving-average plots of training, the TD error by its size.
# - See the policy as arrows on the grid and as an animated GIF.
# - Log all of it to Weights & Biases — offline, with no account needed.

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, display

from qlearn_helpers import Config, evaluate_agent, make_env, record_frames, save_gif, train
from qlearn_helpers.course.plots import moving_average, plot_q_table, plot_training

# %%
env = make_env("CliffWalking-v1")
config = Config(n_training_episodes=2_000)
result = train(env, config, progress=False)

# %% [markdown]
# ## Evaluation: the greedy policy
#
# During training the agent explores, so training rewards understate what it has learned. To
# judge the table we switch exploration off and run a [*greedy evaluation*](glossary.ipynb#evaluation): `evaluate_agent` plays `n_eval_episodes` episodes
# taking the greedy action every step (at most `max_steps`) and returns the mean and standard
# deviation of their total rewards. The world is deterministic, so every episode is the same.

# %%
# NBVAL_CHECK_OUTPUT
mean_reward, std_reward = evaluate_agent(env, config.max_steps, config.n_eval_episodes,
                                         result.Qtable, config.eval_seed)
print(f"mean_reward={mean_reward:.2f} ± {std_reward:.2f}")

# %% [markdown]
# -13 is the best any policy can do: 13 steps at -1 each.
#
# ## Training curves
#
# Three [*moving averages*](glossary.ipynb#moving-average) over 500 episodes (or steps), as in
# the article. Each point is the mean of the 500 values before it, so the curves start at
# episode (or step) 500:

# %%
plot_training(result, window=500)
plt.show()

# %%
# NBVAL_CHECK_OUTPUT
for name, values in [("episode reward", result.episode_returns), ("episode length", result.episode_lengths)]:
    smooth = moving_average(values, 500)
    print(f"{name}: {smooth[0]:.0f} over the first 500 episodes, {smooth[-1]:.0f} over the last 500")
size = moving_average(np.abs(result.training_error), 500)
settled = int(np.flatnonzero(size > 0.001)[-1]) + 500  # the last window still above 0.001 ends here
episode = int(np.searchsorted(np.cumsum(result.episode_lengths), settled))
print(f"|TD error| curve below 0.001 after step {settled:,} (episode {episode}) of {len(result.training_error):,}")

# %% [markdown]
# - **episode reward** climbs from about -940 to about -215. The greedy policy is not what
#   improves here: it already walks the best path after a few hundred episodes (Try this 1).
#   Epsilon falls, so the agent explores less and falls off the cliff less often.
# - **episode length** drops from about 96 steps to about 38: still far above the 13 of the
#   best path, because epsilon is still 0.4 at the end.
# - **training |TD error|** falls to almost zero by about step 38,000 (episode 390). On this
#   deterministic world the values stop changing once they have settled, and from then on no
#   step surprises the agent, exploring steps included.
#
# The third panel averages the *size* of the TD error, $|\delta|$. The article averaged the
# signed $\delta$. From a zero table on this cliff that happens to give the same curve, turned
# over: every error is 0 or negative, because values only ever come down from their optimistic
# start. From a start of -20, below every state's true value (about -10 at worst) though above the
# true value of stepping into the cliff (about -109), the errors turn positive instead: a
# quarter of them, against 0.2 % negative (the cliff steps), the rest exactly 0. And in a world with chance in it, such as the slippery cliff, errors of both signs
# are common and a signed average lets them cancel:

# %%
# NBVAL_CHECK_OUTPUT
low_start = train(env, config.replace(initial_value=-20.0), progress=False).training_error
slippery = train(make_env("CliffWalkingSlippery-v1"), config.replace(env_id="CliffWalkingSlippery-v1"),
                 progress=False).training_error
for name, errors in [("cliff, from zeros", result.training_error), ("cliff, from -20", low_start),
                     ("slippery cliff", slippery)]:
    print(f"{name:18} positive errors: {(errors > 0).mean():5.1%}  negative: {(errors < 0).mean():5.1%}  "
          f"mean delta {errors.mean():8.4f}  mean |delta| {np.abs(errors).mean():.4f}")

# %% [markdown]
# The slippery cliff's signed mean, about -0.03, hides errors that average about 8.4 in size:
# a signed curve would look settled while the agent is still being surprised.
#
# ## The policy on the grid
#
# Each arrow is the greedy action of a cell; the colour is that action's value. Follow the
# arrows from the start (bottom left, row 3, column 0): up, along row 2 just above the cliff,
# and down into the goal. Q-learning learns the *shortest* path, right along the cliff edge.

# %%
plot_q_table(result.Qtable, env)
plt.show()

# %% [markdown]
# ## The learned path as an animation
#
# `record_frames` plays one greedy episode in a world made with `render_mode="rgb_array"`,
# stopping when it is terminated, truncated or `max_steps` long. `save_gif` writes the frames
# as a looping GIF.
#
# The article's loop was `while not terminated or truncated`. Python reads that as
# `(not terminated) or truncated`: once an episode is truncated the condition stays true and
# the loop never stops. It had no step cap either, so a greedy policy that walks in circles
# ran forever. The two readings differ exactly when an episode is truncated:

# %%
# NBVAL_CHECK_OUTPUT
terminated, truncated = False, True
print("not terminated or truncated   ->", not terminated or truncated, " (keeps going)")
print("not (terminated or truncated) ->", not (terminated or truncated), "(stops)")

# %%
render_env = make_env("CliffWalking-v1", render_mode="rgb_array")
frames = record_frames(render_env, result.Qtable, config.max_steps, seed=config.seed)
Path("runs").mkdir(exist_ok=True)
gif_path = save_gif(frames, "runs/greedy_path.gif", fps=4)
print(len(frames), "frames")
display(Image(filename=str(gif_path)))

# %% [markdown]
# ## Tracking with Weights & Biases
#
# W&B keeps every run's configuration, curves and media in one place. `start_run` never stops
# at a login prompt: it goes **online** only when a key is already configured (`wandb login`,
# or the `WANDB_API_KEY` variable) and the server answers within a few seconds, and runs
# **offline** otherwise, writing the run to disk.
# Upload an offline run later with the `wandb sync` command it prints. `mode="disabled"`
# switches tracking off.
#
# We log per-episode reward, length and epsilon as W&B charts, the training figure as an
# image, the GIF as a video, the Q-table as a table and the evaluation in the run summary.

# %%
from qlearn_helpers.command.tracking import log_results, log_training, start_run, sync_command

run = start_run(config, mode="auto", directory="runs")
log_training(run, result)
log_results(run, figures={"training": plot_training(result)}, gif_path=gif_path,
            Qtable=result.Qtable, evaluation=(mean_reward, std_reward))
print("W&B mode:", run.settings.mode)
print(sync_command(run) or "online run: see the link W&B printed")
run.finish()
plt.close("all")

# %% [markdown]
# To go online:
#
# - **In JupyterLab or a terminal:** run `wandb login` once in a terminal (or set
#   `WANDB_API_KEY`), then run this notebook again, or `WANDB_MODE=online make run`.
# - **In Colab:** open the key icon (**Secrets**) in the left bar, add a secret named
#   `WANDB_API_KEY` holding your key from wandb.ai/authorize, and switch on *Notebook access*.
#   `start_run` reads it from there (`google.colab.userdata`); nothing asks you to type it. If
#   the secret is missing or access is not granted, the run stays offline and says why.
# - **Upload an offline run** later, from anywhere: `wandb sync` with the folder printed above
#   (in Colab, prefix it with `!` in a cell).
#
# ## Recap
#
# - Evaluate greedily; the best mean on CliffWalking is -13, and our agent reaches it.
# - Moving averages make noisy training curves readable; average the TD error by its size.
# - Arrows on the grid and a GIF show *what* was learned, not just how well.
# - W&B tracks runs offline by default here; `wandb sync` uploads them.
#
# ## Try this
#
# 1. Train with `config.replace(n_training_episodes=100)` and evaluate that table, then the same
#    with 200 episodes. Look for -99 after 100 episodes: the greedy path still runs in a loop and
#    never reaches the goal within the 99 steps. After 200 look for -13.
# 2. Plot with `plot_training(result, window=50)`. Look for much noisier curves: the window
#    trades smoothness for detail.
# 3. Record the GIF of a table trained for 30 episodes. Look for where the greedy path goes
#    wrong: along row 2 to column 6, then up, and back and forth between the two top cells of
#    column 6. Look also for the recording stopping at `max_steps`: 100 frames.
#
# ## Check yourself


# %%
from qlearn_helpers.grading.quiz import quiz

quiz("06_evaluation")

# %% [markdown]
# <!-- answer key of quiz 06_evaluation: written from qlearn_helpers/grading/quizzes/06_evaluation.toml by the build -->
# <details><summary><b>Reading without running the notebook?</b> Open this for the questions; each answer is folded under its question.</summary>
#
# **1. Why evaluate with the greedy policy instead of reading the training rewards?**
#
# - (a) Training rewards are not recorded.
# - (b) Evaluation trains the agent further.
# - (c) Training rewards include random exploring moves; the greedy policy is what was learned.
#
# <details><summary>Answer</summary>
#
# **(c) Training rewards include random exploring moves; the greedy policy is what was learned.** With epsilon still about 0.4 at episode 2,000, training rewards understate the policy.
#
# - Not (a): They are: result.episode_returns holds them.
# - Not (b): Evaluation only plays; it never changes the table.
#
# </details>
#
# **2. On the cliff, starting from zeros, every TD error is 0 or negative. Why plot |TD error| anyway?**
#
# - (a) |TD error| is the loss that training minimises.
# - (b) In a world with chance in it, such as the slippery cliff, errors of both signs are common and cancel in a signed average.
# - (c) Negative numbers cannot be plotted.
#
# <details><summary>Answer</summary>
#
# **(b) In a world with chance in it, such as the slippery cliff, errors of both signs are common and cancel in a signed average.** There the signed mean is about -0.03 while the errors average about 8.4 in size: the size is what says how surprised the agent still is.
#
# - Not (a): Tabular Q-learning applies its update rule; no loss is minimised. |TD error| only measures how far the values still are from their targets.
# - Not (c): They can; the issue is cancelling, not plotting.
#
# </details>
#
# **3. Why does `record_frames` cap the episode at `max_steps`?**
#
# - (a) To make the animation faster.
# - (b) A greedy policy can loop forever; the article's loop `while not terminated or truncated` never stopped once truncated, and had no cap.
# - (c) GIFs cannot hold more than 99 frames.
#
# <details><summary>Answer</summary>
#
# **(b) A greedy policy can loop forever; the article's loop `while not terminated or truncated` never stopped once truncated, and had no cap.** Operator precedence made it `(not terminated) or truncated`.
#
# - Not (a): Speed is set by fps; the cap stops endless episodes.
# - Not (c): GIFs can be longer; the cap is about loops.
#
# </details>
#
# **4. What does W&B need to log a run in this course?**
#
# - (a) A network connection.
# - (b) Nothing: without a key it runs offline, and `wandb sync` uploads later.
# - (c) An account, logged in from the notebook first.
#
# <details><summary>Answer</summary>
#
# **(b) Nothing: without a key it runs offline, and `wandb sync` uploads later.** start_run never waits at a login prompt.
#
# - Not (a): Offline mode writes the run to disk.
# - Not (c): The course never logs in from a notebook: no key means an offline run.
#
# </details>
#
# </details>

# %% [markdown]
# ## Your turn
#
# Open [exercise 6 — evaluation](../exercises/06_evaluation.ipynb)
# ([in Colab](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/exercises/06_evaluation.ipynb))
# and write `evaluate_agent`; its checker tells you what to fix. A worked version is in
# `solutions/`, for afterwards.
#
# **Next:** [Chapter 7 — SARSA vs Q-learning on the cliff](07_sarsa_vs_q_learning.ipynb): two
# relatives of Q-learning, and why they learn a different path.
