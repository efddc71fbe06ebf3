# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/07_sarsa.ipynb)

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
# # Exercise 7 — The SARSA update
#
# SARSA learns from the quintuple $(s, a, r, s', a')$, where $a'$ is the action the agent
# **will really take** in $s'$:
#
# $$Q(s, a) \leftarrow Q(s, a) + \alpha\,\big(r + \gamma\, Q(s', a') - Q(s, a)\big)$$
#
# with the future term dropped when `terminated`. As before: update in place and return the
# TD error.

# %%
import matplotlib.pyplot as plt

from qlearn_helpers import Config, evaluate_agent, make_env, train, transition_table
from qlearn_helpers.course.experiments import greedy_path
from qlearn_helpers.course.plots import plot_paths
from qlearn_helpers.grading import check_sarsa_update, require_checked


# %%
def sarsa_update(Qtable, state, action, reward, new_state, new_action, terminated,
                 learning_rate, discount_factor):
    """Move Q[state, action] towards the SARSA target; return the TD error."""
    ### BEGIN SOLUTION
    future = 0.0 if terminated else Qtable[new_state, new_action]
    td_error = reward + discount_factor * future - Qtable[state, action]
    Qtable[state, action] += learning_rate * td_error
    return td_error
    ### END SOLUTION


# %% tags=["nbval-check-output"]
check_sarsa_update(sarsa_update)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_sarsa_update(sarsa_update, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# With your rule checked, train SARSA **with your `sarsa_update`** (`train(..., update=...)` uses
# your function for every step) next to the package's Q-learning, on Sutton & Barto's settings
# for the cliff (Example 6.6: epsilon fixed at 0.1, step size 0.5, no discount), and read each
# table's greedy policy:

# %% tags=["nbval-check-output"]
require_checked(sarsa_update)
env = make_env()
config = Config(n_training_episodes=500, learning_rate=0.5, discount_factor=1.0,
                min_epsilon=0.1, max_epsilon=0.1, decay_rate=0.0, max_steps=10_000)
tables = {
    "Q-learning": train(env, config, progress=False).Qtable,
    "SARSA, your sarsa_update": train(env, config, progress=False, algorithm="sarsa",
                                      update=sarsa_update).Qtable,
}
paths = {name: greedy_path(table, transition_table(env)) for name, table in tables.items()}
for name, table in tables.items():
    print(f"{name}: greedy reward {evaluate_agent(env, 100, 1, table, None)[0]:.0f}, "
          f"{len(paths[name]) - 1} steps")

# %% [markdown]
# The two greedy paths drawn over the grid (grey: the cliff). Q-learning's runs right along the
# cliff's edge, the shortest way; SARSA's climbs to the top row for most of the way. SARSA values
# each step by the action it really takes next, and with epsilon 0.1 some of those are random:
# next to the edge, one of them falls.

# %%
require_checked(sarsa_update)
fig, ax = plt.subplots(figsize=(9, 3.2), layout="constrained")
plot_paths(ax, paths, env)
ax.set_title("Greedy paths after 500 episodes, epsilon 0.1")
plt.show()

# %% [markdown]
# ## Why? A question to think about
#
# **With epsilon at 0, both methods act greedily. Are Q-learning and SARSA then the same
# algorithm?** (Sutton & Barto, 2018, Exercise 6.12.)
#
# <details><summary>A model answer</summary>
#
# Almost, but not quite. With greedy choices their targets agree: SARSA's $a'$ is the best
# action of $s'$, so $Q(s', a') = \max_{a'} Q(s', a')$. What differs is *when* the next action is
# chosen. SARSA chooses $a'$ **before** it updates $Q(s, a)$, and then takes it. Q-learning
# chooses its next action **after** the update.
#
# The two orders differ only when the update changes a value of $s'$, that is when $s' = s$.
# On the cliff that is common: every bump into a wall leaves the agent where it was. After the
# bump, Q-learning sees the lowered value and may turn away; SARSA has already chosen to push
# the wall again.
#
# Try it: `Config(n_training_episodes=50, max_epsilon=0.0, min_epsilon=0.0, decay_rate=0.0)`,
# trained with `algorithm="q_learning"` and with `algorithm="sarsa"`. Episode 2 takes 21 steps
# for Q-learning and 35 for SARSA, and the tables end up to 21 apart. Both greedy policies
# still score −13.
#
# </details>
