# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/solutions/02_q_table.ipynb)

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
# # Exercise 2 — Initialise the Q-table
#
# Write `initialize_q_table(state_space, action_space)`: it returns a numpy array of zeros with
# one **row per state** and one **column per action**. Both arguments are whole numbers, the
# number of states and the number of actions (48 and 4 on CliffWalking). The values must be
# floats, as `np.zeros` makes them. Replace `raise NotImplementedError()` with your code, run
# the cell, then run the check below it: it tries several sizes, not only 48 × 4.

# %%
import numpy as np

from qlearn_helpers.grading import check_initialize_q_table, require_checked


# %%
def initialize_q_table(state_space, action_space):
    """A table of zeros: state_space rows, action_space columns."""
    ### BEGIN SOLUTION
    return np.zeros((state_space, action_space))
    ### END SOLUTION


# %% tags=["nbval-check-output"]
check_initialize_q_table(initialize_q_table)
### BEGIN HIDDEN TESTS
for seed in range(1, 6):  # five more sets of cases, drawn from other seeds
    check_initialize_q_table(initialize_q_table, seed=seed)
### END HIDDEN TESTS

# %% [markdown]
# Once the check passes, your table fits CliffWalking:

# %% tags=["nbval-check-output"]
require_checked(initialize_q_table)
Qtable = initialize_q_table(48, 4)
print(Qtable.shape, Qtable.sum())

# %% [markdown]
# ## Why? (a question to answer in words)
#
# The check insists on floats. Why must a Q-table hold floats and not integers? Think of the
# first update of chapter 5: the agent steps *up* from the start (reward -1), and the value
# moves 0.7 of the way there. Write your answer, then open the model answer.
#
# <details><summary>Model answer</summary>
#
# One update moves a value by a fraction of the way, here by 0.7 x (-1) = -0.7. An integer
# table cuts -0.7 to 0 when it stores it. Every small step is lost, and the table never moves.
# The cell below runs that update on an integer table and on a float one.
#
# </details>

# %% tags=["nbval-check-output"]
from qlearn_helpers import q_learning_update

for kind in (int, float):
    table = np.zeros((48, 4), dtype=kind)
    q_learning_update(table, 36, 0, -1.0, 24, False, 0.7, 0.95)
    print(f"{kind.__name__:5} table after one update up from the start: Q(36, up) = {table[36, 0]}")

