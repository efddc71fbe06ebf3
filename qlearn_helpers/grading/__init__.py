"""What judges a learner's code: the exercises' checkers, the capstone's grade and the quizzes.

Exercises, nbgrader and the tests import it; nothing else in the package does. Each checker
runs the learner's function on fully seeded cases, compares it with the package's own and
names the mistake (`checks`, `loops`, with `probes` watching the code and `mistakes` the
catalogue of typical wrong answers; each check runs in a child process it can stop);
`require_checked` stops a later cell until its check passed; `frozen_lake` grades exercise 8's
whole agent; `capstone` grades chapter 11; `quiz` shows the quizzes.
"""

from .capstone import check_capstone, log_capstone
from .checks import (
    ExerciseError,
    check_decay_epsilon,
    check_double_q_learning_update,
    check_epsilon_greedy,
    check_evaluate_agent,
    check_initialize_q_table,
    check_q_learning_update,
    check_sarsa_update,
    check_train,
)
from .frozen_lake import check_frozen_lake
from .judging import require_checked
from .prediction import check_td0_prediction

__all__ = ["ExerciseError", "check_initialize_q_table", "check_epsilon_greedy", "check_decay_epsilon",
           "check_q_learning_update", "check_sarsa_update", "check_double_q_learning_update",
           "check_evaluate_agent", "check_train", "check_capstone", "log_capstone", "check_td0_prediction",
           "check_frozen_lake", "require_checked"]
