# %% [markdown]
# [![Open In Colab](https://colab.research.google.com/assets/colab-badge.svg)](https://colab.research.google.com/github/qlearn-course/qlearn-course/blob/main/notebooks/progress.ipynb)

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
# # Your progress
#
# Every checker that passes writes it down, and so does the last cell of each chapter. The file
# stays on your machine: `qlearn_progress.json` in the course folder (in Colab, in `/content`,
# which a new Colab session starts without). Nothing goes online. `progress_file()` gives its
# exact place.
#
# Run the cell below to see where you are.

# %%
from qlearn_helpers.grading.progress import reset_progress, show_progress

show_progress()

# %% [markdown]
# ## Start again
#
# `reset_progress()` forgets everything recorded: it removes that one file and nothing else.
# Set `START_AGAIN = True` below and run the cell.

# %%
START_AGAIN = False
if START_AGAIN:
    reset_progress()
    show_progress()
