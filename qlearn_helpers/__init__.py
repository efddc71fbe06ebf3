"""Helpers behind the qlearn-course notebooks: tabular Q-learning on Gymnasium's toy-text worlds.

The package is a core and three wings; each part imports only from the ones below it
(docs/architecture.md draws it):

    grading/   what judges a learner's code: the exercises' checkers, the capstone's grade,
               the quizzes. Exercises, nbgrader and the tests import it; nothing below does.
    command/   `python -m qlearn_helpers train`: the flags, W&B behind one switch, the run
               folder and everything the command promises about faults.
    course/    what the lessons show beyond one agent: many runs at once (train_many), the
               exact answers (value_iteration), the book's experiments, plots, the explorer.
    core       this folder's own modules: config and errors; tabular (the Q-table, the
               policies and the update rules the exercises ask for); algorithms (their one
               table); training (train); evaluation (evaluate_agent); recording (frames, GIF);
               worlds and transitions (make_env, the world's model); binning, maxbias.

Names kept from the article on purpose, so its readers recognise them: `Qtable` (not PEP 8's
q_table), `evaluate_agent(env, max_steps, n_eval_episodes, Qtable, seed)` with its arguments in
the article's order and `seed` a list of per-episode reset seeds, `training_error` (the TD
errors), `initialize_q_table`, `decay_epsilon`, and Config's field names (the article's
`configs`).

`from qlearn_helpers import train` loads only the module that defines it: the table below says
which, so `python -m qlearn_helpers` can make a Ctrl-C during its start-up one quiet line.
"""

from importlib import import_module

_HOME = {
    "Config": "config", "QLearnError": "errors",
    "initialize_q_table": "tabular", "greedy_action": "tabular", "epsilon_greedy": "tabular",
    "decay_epsilon": "tabular", "q_learning_update": "tabular", "sarsa_update": "tabular",
    "expected_sarsa_update": "tabular", "double_q_learning_update": "tabular",
    "ALGORITHMS": "algorithms",
    "train": "training", "TrainingResult": "training",
    "evaluate_agent": "evaluation",
    "record_frames": "recording", "save_gif": "recording",
    "make_env": "worlds", "WORLDS": "worlds", "transition_table": "transitions",
}
"""Each public name of the core -> the module that defines it."""

__all__ = list(_HOME)


def __getattr__(name: str) -> object:
    if name not in _HOME:
        raise AttributeError(f"module 'qlearn_helpers' has no attribute {name!r}")
    return getattr(import_module(f".{_HOME[name]}", __name__), name)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOME))
