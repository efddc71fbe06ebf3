"""Progress is recorded where the learner works, shown the same everywhere, and can be reset."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from qlearn_helpers import QLearnError
from qlearn_helpers.grading import progress

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def where(tmp_path, monkeypatch):
    file = tmp_path / "course" / "qlearn_progress.json"
    monkeypatch.setenv("QLEARN_PROGRESS", str(file))
    return file


def test_the_file_sits_in_the_course_folder_above_the_notebooks(tmp_path, monkeypatch):
    monkeypatch.delenv("QLEARN_PROGRESS", raising=False)
    (tmp_path / "exercises").mkdir()
    monkeypatch.chdir(tmp_path / "exercises")
    assert progress.progress_file() == tmp_path / "qlearn_progress.json"
    monkeypatch.chdir(tmp_path)  # Colab's /content: the folder itself
    assert progress.progress_file() == tmp_path / "qlearn_progress.json"


def test_passes_chapters_and_the_capstone_are_recorded_and_shown(where):
    assert "0 of" in repr(progress.show_progress())
    progress.record_pass("initialize_q_table")
    progress.record_pass("epsilon_greedy")
    progress.record_capstone("Taxi", 0.971, True)
    shown = progress.show_progress(read="03_epsilon_greedy")
    text, page = repr(shown), shown._repr_html_()
    assert "exercise 02_q_table" in text and "1 of 1 checks passed: ✓ initialize_q_table" in text
    assert "1 of 2 checks passed: ✓ epsilon_greedy, · decay_epsilon" in text
    assert "97.1 % of the best possible, passed" in text and "FrozenLake8x8" in text
    assert "✓ 03" in text and "<table>" in page and "✓ initialize_q_table" in page
    assert set(json.loads(where.read_text())) == {"read", "passed", "capstone"}


def test_reset_forgets_everything_and_only_removes_its_own_file(where):
    progress.record_pass("train")
    (where.parent / "mine.txt").write_text("my notes")
    progress.reset_progress()
    assert not where.exists() and (where.parent / "mine.txt").read_text() == "my notes"
    assert "0 of 2 checks passed" in repr(progress.show_progress())
    progress.reset_progress()  # twice is fine


def test_a_broken_or_unwritable_file_never_costs_a_check(where):
    where.parent.mkdir(parents=True)
    where.write_text("{not json")
    assert "0 of 1 checks passed" in repr(progress.show_progress())
    progress.record_pass("train")
    assert json.loads(where.read_text())["passed"].keys() == {"train"}
    where.unlink()
    where.mkdir()  # a folder where the file should be: the record is lost, quietly
    progress.record_pass("evaluate_agent")
    assert not list(where.parent.glob(".*partial"))


def test_an_unknown_chapter_is_refused(where):
    with pytest.raises(QLearnError, match="read must be a chapter, one of 01_environment"):
        progress.show_progress(read="99_nothing")


def test_the_exercises_table_names_what_the_solutions_checks_print():
    for exercise, names in progress.EXERCISES.items():
        notebook = json.loads((ROOT / "solutions" / f"{exercise}.ipynb").read_text())
        printed = "".join(line for cell in notebook["cells"] for out in cell.get("outputs", [])
                          for line in out.get("text", []))
        passed = list(dict.fromkeys(re.findall(r"✓ (\w+) is correct", printed)))
        assert tuple(passed) == names, exercise


def test_a_check_that_passes_records_it_and_one_that_fails_does_not(where):
    from qlearn_helpers.grading import ExerciseError, check_decay_epsilon, check_initialize_q_table

    def my_table(state_space, action_space):  # the learner's own, not the package's
        return np.zeros((state_space, action_space))

    check_initialize_q_table(my_table)
    with pytest.raises(ExerciseError):
        check_decay_epsilon(lambda episode, min_epsilon, max_epsilon, decay_rate: max_epsilon)
    assert set(json.loads(where.read_text())["passed"]) == {"initialize_q_table"}


def test_two_processes_recording_at_once_lose_nothing(where):
    import subprocess
    import sys

    code = ("import sys\nfrom qlearn_helpers.grading import progress\n"
            "for i in range(150):\n    progress.record_pass(f'{sys.argv[1]}{i}')\n")
    writers = [subprocess.Popen([sys.executable, "-c", code, tag]) for tag in "ab"]
    assert [w.wait(timeout=120) for w in writers] == [0, 0]
    assert len(json.loads(where.read_text())["passed"]) == 300
