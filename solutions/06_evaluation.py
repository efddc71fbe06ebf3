# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/06_evaluation.ipynb)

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
# # Exercise 6 — Evaluate the greedy policy
#
# Write `evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed)` with the article's
# signature. For each of the `n_eval_episodes` episodes: reset, with
# `env.reset(seed=seed[episode])` when the seed list is not empty and a plain `env.reset()` when
# it is (`Config().eval_seed` is the empty tuple `()`); then up to `max_steps` times take the
# **greedy** action, `np.argmax(Qtable[state])`, and add up the rewards, stopping when
# terminated or truncated. Return `(mean, std)` of the episode totals (`np.mean`, `np.std`).

# %%
import numpy as np

from qlearn_helpers import Config, make_env, train
from qlearn_helpers.grading import check_evaluate_agent, require_checked


# %%
def evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed):
    """Mean and standard deviation of the greedy policy's total reward per episode."""
    ### BEGIN SOLUTION
    episode_rewards = []
    for episode in range(n_eval_episodes):
        state, info = env.reset(seed=seed[episode]) if seed else env.reset()
        total_rewards_ep = 0
        for step in range(max_steps):
            action = int(np.argmax(Qtable[state]))
            state, reward, terminated, truncated, info = env.step(action)
            total_rewards_ep += reward
            if terminated or truncated:
                break
        episode_rewards.append(total_rewards_ep)
    return float(np.mean(episode_rewards)), float(np.std(episode_rewards))
    ### END SOLUTION


# %% tags=["nbval-check-output"]
check_evaluate_agent(evaluate_agent)
### BEGIN HIDDEN TESTS
for seed in range(1, 4):  # three more sets of tables, seeds and worlds
    check_evaluate_agent(evaluate_agent, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# Now judge a freshly trained agent with your function. The best possible mean is -13.

# %% tags=["nbval-check-output"]
require_checked(evaluate_agent)
env = make_env("CliffWalking-v1")
config = Config(n_training_episodes=1_000)
Qtable = train(env, config, progress=False).Qtable
mean_reward, std_reward = evaluate_agent(env, config.max_steps, config.n_eval_episodes, Qtable,
                                         config.eval_seed)
assert mean_reward == -13.0, mean_reward
print(f"mean_reward={mean_reward:.1f} ± {std_reward:.1f}")

# %% [markdown]
# ## Why? A question to think about
#
# **On the cliff your evaluation says `mean_reward=-13.0 ± 0.0` over 100 episodes. What does
# that 0 not tell you?**
#
# <details><summary>A model answer</summary>
#
# The spread is taken over the episodes of *one* greedy policy. On the deterministic cliff a
# greedy policy plays the same episode every time, so the 100 episodes are copies: the spread
# is 0 for any table, good or bad.
#
# It says nothing about how much the result depends on training. Train 200 episodes with
# `Config(n_training_episodes=200, seed=s)` for the seeds 0 to 7: three tables score −13 and
# five loop at −99, each of them with a spread of 0. To judge a setting, train several runs
# and look at the spread *between* them, as chapters 8 and 9 do.
#
# </details>
