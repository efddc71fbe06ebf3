"""After a failed check, the exercise's later cells stop with one line, never a NameError.

Each exercise runs cell by cell, as a learner who runs on after a failed check would: once as
released (every function still `raise NotImplementedError()`), and for chapter 7 with the
solution's sarsa_update broken. Every cell after the check must either run or stop with the
course's ExerciseError.
"""

import os
import re
from pathlib import Path

import jupytext
import matplotlib
import pytest

from qlearn_helpers.grading import ExerciseError

ROOT = Path(__file__).resolve().parents[1]
EXERCISES = sorted(p.name for p in (ROOT / "exercises").glob("[0-9]*.py") if "capstone" not in p.name)


def run_cells(source: str, tmp_path) -> list[tuple[str, BaseException | None]]:
    """(first line, exception or None) of each code cell of a py:percent notebook, run in order."""
    matplotlib.use("Agg")
    notebook = jupytext.reads(source, fmt="py:percent")
    namespace, results = {"__name__": "__main__"}, []
    here = os.getcwd()
    os.chdir(tmp_path)  # whatever a cell writes stays in the test's folder
    try:
        for cell in notebook.cells:
            if cell.cell_type != "code":
                continue
            try:
                exec(compile(cell.source, "<cell>", "exec"), namespace)
                results.append((cell.source, None))
            except Exception as err:  # noqa: BLE001 - each cell's outcome is what is tested
                results.append((cell.source, err))
    finally:
        os.chdir(here)
    return results


def after_the_first_failed_check(results):
    first = next(i for i, (source, err) in enumerate(results) if "check_" in source and err)
    return results[first], results[first + 1:]


@pytest.mark.parametrize("name", EXERCISES)
def test_an_exercise_run_as_released_stops_each_later_cell_in_one_line(name, tmp_path):
    results = run_cells((ROOT / "exercises" / name).read_text(), tmp_path)
    (_, failed), later = after_the_first_failed_check(results)
    assert isinstance(failed, ExerciseError) and "not written yet" in str(failed)
    errors = [err for _, err in later if err is not None]
    assert errors, "some cell after the check uses the learner's function"
    assert all(isinstance(err, ExerciseError) and "\n" not in str(err) for err in errors), errors
    assert any("has not passed check_" in str(err) for err in errors)


def test_a_wrong_function_stops_the_cells_after_its_check(tmp_path):
    source = (ROOT / "solutions" / "07_sarsa.py").read_text()
    broken = re.sub(r"future = 0\.0 if terminated else Qtable\[new_state, new_action\]",
                    "future = Qtable[new_state, new_action]", source)
    assert broken != source
    results = run_cells(broken, tmp_path)
    (_, failed), later = after_the_first_failed_check(results)
    assert "when terminated is True there is no next state" in str(failed)
    errors = [err for _, err in later if err is not None]
    assert len(errors) == 2  # the training cell and the plot of its paths: no NameError: paths
    assert all(str(err) == "sarsa_update has not passed check_sarsa_update(sarsa_update) yet: that "
               "cell says what to fix; this cell runs once it passes" for err in errors)
