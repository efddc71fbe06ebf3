"""require_checked lets a later cell run only with the very function that passed its check."""

import numpy as np
import pytest

from qlearn_helpers.grading import ExerciseError, require_checked
from qlearn_helpers.grading.checks import check_initialize_q_table

CHANGED = ("initialize_q_table has changed since it passed: run "
           "check_initialize_q_table(initialize_q_table) again")


def passing(fill=0.0, *, shape_of=None):
    def initialize_q_table(state_space, action_space, fill=fill, *, kind=shape_of):
        return np.full((state_space, action_space), fill)
    return initialize_q_table


def test_the_same_code_defined_again_is_accepted():
    check_initialize_q_table(passing())
    require_checked(passing())  # a new function object, as when its cell runs again


@pytest.mark.parametrize("other", [passing(fill=1.0), passing(shape_of="ones")])
def test_other_default_values_are_a_change(other):
    check_initialize_q_table(passing())
    with pytest.raises(ExerciseError) as err:
        require_checked(other)
    assert str(err.value) == CHANGED


def test_defaults_that_cannot_be_pickled_are_compared_as_objects():
    marker = lambda: 0  # noqa: E731 - a default pickle cannot write
    check_initialize_q_table(passing(shape_of=marker))
    require_checked(passing(shape_of=marker))
    with pytest.raises(ExerciseError, match="has changed since it passed"):
        require_checked(passing(shape_of=lambda: 0))
