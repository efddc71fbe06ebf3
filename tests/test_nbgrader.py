"""The real nbgrader on the course directory tools/nbgrader_course.py writes: the release is
exactly exercises/, and autograding gives the solution full marks, the untouched release zero,
a known mistake the loss of that part only, and a learner tuned to the visible checks the loss
of the hidden ones (the solutions' own hidden tests: the checkers on other seeds and settings). One
temporary course, one autograde pass for every submission."""

import csv
import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from qlearn_helpers import Config

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import nbgrader_course as course  # noqa: E402

# One known mistake per exercise: (text in the solution, its replacement, the checker that must
# catch it). Exercises without an entry are submitted solved by this learner.
MISTAKES = {
    "02_q_table": ("np.zeros((state_space, action_space))", "np.zeros((action_space, state_space))",
                   "check_initialize_q_table"),
    "03_epsilon_greedy": ("math.exp(-decay_rate * episode)", "max(0.0, 1 - decay_rate * episode)",
                          "check_decay_epsilon"),
    "04_values": ("reward if terminated else", "reward if False else", "check_td0_prediction"),
    "05_training": ("            state = new_state\n", "", "check_train"),
    "06_evaluation": ("            if terminated or truncated:\n                break\n", "",
                      "check_evaluate_agent"),
    "07_sarsa": ("Qtable[new_state, new_action]", "np.max(Qtable[new_state])", "check_sarsa_update"),
    # The calm lake made with FrozenLake's default, which slips: only the calm lake's cell loses.
    "08_frozen_lake": ('make_env("FrozenLake-v1", is_slippery=False)', 'make_env("FrozenLake-v1")',
                       "check_frozen_lake_calm_lake"),
    "10_double_q_learning": ("future = 0.0 if terminated else Qtable_b[new_state, best_next]",
                             "future = 0.0 if terminated else Qtable_a[new_state, best_next]",
                             "check_double_q_learning_update"),  # the same table chooses and values
    "11_capstone": ("n_training_episodes=5_000", "n_training_episodes=300", "check_capstone_lake_choices"),
}


# A train() that makes CliffWalking's table whatever the world: the visible check trains on the
# cliff only, the hidden ones on the slippery lake and Taxi as well.
CLIFF_ONLY = ("initialize_q_table(env.observation_space.n, env.action_space.n)", "initialize_q_table(48, 4)")


def tuned_learner():
    """An initialize_q_table written only for the sizes the visible check asks about."""
    import numpy as np

    from qlearn_helpers.grading.checks import check_initialize_q_table

    asked = []
    check_initialize_q_table(lambda s, a: asked.append((s, a)) or np.zeros((s, a)))
    return f'''def initialize_q_table(state_space, action_space):
    """Zeros for the sizes the visible check tries, and nothing right elsewhere."""
    if (state_space, action_space) in {set(asked)!r}:
        return np.zeros((state_space, action_space))
    return np.ones((state_space, action_space))'''


def nbgrader(root, *args):
    """Run the nbgrader command in the course directory (alembic, which it calls, beside it)."""
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    proc = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=root, env=env,
                          capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0 and "ERROR" not in proc.stderr, proc.stderr[-4000:]
    return proc


def cells(nb):
    return [(c.cell_type, c.source) for c in nb.cells]


def by_id(nb):
    return {c.metadata["nbgrader"]["grade_id"]: c for c in nb.cells if "nbgrader" in c.metadata}


def submit(root, student, name, nb):
    target = root / "submitted" / student / name / f"{name}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, target)


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    root = tmp_path_factory.mktemp("course")
    names = course.write(root)

    nbgrader(root, "generate_assignment", "*")
    for name in names:
        release = nbformat.read(root / "release" / name / f"{name}.ipynb", as_version=4)
        source = by_id(nbformat.read(root / "source" / name / f"{name}.ipynb", as_version=4))
        solved, mistaken = nbformat.from_dict(release), nbformat.from_dict(release)
        for grade_id, cell in by_id(solved).items():
            if cell.metadata["nbgrader"]["solution"]:
                cell.source = source[grade_id].source
        for grade_id, cell in by_id(mistaken).items():
            if cell.metadata["nbgrader"]["solution"]:
                cell.source = source[grade_id].source
                if name in MISTAKES and MISTAKES[name][0] in cell.source:
                    cell.source = cell.source.replace(*MISTAKES[name][:2])
        assert cells(mistaken) != cells(solved) or name not in MISTAKES, f"{name}: update MISTAKES"
        if name == "05_training":  # a loop that works on the visible check's world only
            tuned = nbformat.from_dict(solved)
            by_id(tuned)["train"].source = by_id(tuned)["train"].source.replace(*CLIFF_ONLY)
            assert cells(tuned) != cells(solved)
            submit(root, "tuned", name, tuned)
        submit(root, "solved", name, solved)
        submit(root, "untouched", name, release)
        submit(root, "mistaken", name, mistaken)
    tuned = nbformat.read(root / "release" / "02_q_table" / "02_q_table.ipynb", as_version=4)
    by_id(tuned)["initialize_q_table"].source = tuned_learner()
    submit(root, "tuned", "02_q_table", tuned)

    nbgrader(root, "autograde", "*")
    nbgrader(root, "export")
    with open(root / "grades.csv", newline="") as f:
        rows = {(r["student_id"], r["assignment"]): r for r in csv.DictReader(f)}
    return root, names, rows


def cell_scores(root, student, name):
    """Points per autograded cell, read back from nbgrader's gradebook."""
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{root / 'gradebook.db'}", course.COURSE_ID) as gb:
        notebook = gb.find_submission_notebook(name, name, student)
        return {g.name: (g.score, g.max_score) for g in notebook.grades if g.max_score}


def test_the_release_is_exactly_what_exercises_ships(graded):
    root, names, _ = graded
    assert names == sorted(p.stem for p in (ROOT / "exercises").glob("*.ipynb"))
    for name in names:
        release = nbformat.read(root / "release" / name / f"{name}.ipynb", as_version=4)
        assert cells(release) == cells(nbformat.read(ROOT / "exercises" / f"{name}.ipynb", as_version=4))
        assert "HIDDEN TESTS" not in str(cells(release))


def test_the_source_marks_solutions_tests_and_read_only_cells(graded):
    root, names, _ = graded
    for name in names:
        nb = nbformat.read(root / "source" / name / f"{name}.ipynb", as_version=4)
        kinds = [c.metadata["nbgrader"] for c in nb.cells]
        assert all(k["solution"] + k["grade"] + (k["locked"] and not k["grade"]) == 1 for k in kinds)
        for cell, kind in zip(nb.cells, kinds):
            assert kind["solution"] == ("BEGIN SOLUTION" in cell.source)
            if kind["grade"]:
                assert kind["points"] == sum(course.POINTS[n] for n in course.checkers_called(cell.source))
                assert kind["locked"] and kind["grade_id"].startswith("check_")
        assert any(k["solution"] for k in kinds) and any(k["grade"] for k in kinds)


def test_the_solution_gets_full_marks(graded):
    root, names, rows = graded
    for name in names:
        row = rows[("solved", name)]
        assert float(row["score"]) == float(row["max_score"]) > 0, row
        assert all(score == top for score, top in cell_scores(root, "solved", name).values())


def test_the_untouched_release_gets_zero(graded):
    root, names, rows = graded
    for name in names:
        assert float(rows[("untouched", name)]["score"]) == 0.0


def test_a_known_mistake_loses_that_part_and_keeps_the_others(graded):
    root, names, rows = graded
    for name in names:
        scores = cell_scores(root, "mistaken", name)
        caught = MISTAKES[name][2] if name in MISTAKES else None
        for grade_id, (score, top) in scores.items():
            assert score == (0 if grade_id == caught else top), (name, grade_id, score)
        lost = scores[caught][1] if caught else 0
        assert float(rows[("mistaken", name)]["score"]) == float(rows[("mistaken", name)]["max_score"]) - lost


def test_the_double_q_mistake_is_named_in_the_graded_notebook(graded):
    root, _, _ = graded
    graded_nb = nbformat.read(root / "autograded" / "mistaken" / "10_double_q_learning" /
                              "10_double_q_learning.ipynb", as_version=4)
    outputs = str(by_id(graded_nb)["check_double_q_learning_update"].outputs)
    assert "ExerciseError" in outputs and "you valued the action with the table that chose it" in outputs


def test_hidden_tests_run_at_grading_and_catch_code_tuned_to_the_visible_checks(graded):
    root, _, rows = graded
    assert float(rows[("tuned", "02_q_table")]["score"]) == 0.0
    graded_nb = nbformat.read(root / "autograded" / "tuned" / "02_q_table" / "02_q_table.ipynb",
                              as_version=4)
    check = by_id(graded_nb)["check_initialize_q_table"]
    assert "BEGIN HIDDEN TESTS" in check.source  # nbgrader put the hidden test back
    outputs = str(check.outputs)
    assert "✓ initialize_q_table is correct" in outputs and "ExerciseError" in outputs


def test_hidden_tests_train_on_other_worlds_than_the_visible_check(graded):
    root, _, rows = graded
    assert cell_scores(root, "tuned", "05_training") == {"check_q_learning_update": (2, 2),
                                                          "check_train": (0, 3)}
    assert float(rows[("tuned", "05_training")]["score"]) == 2.0
    graded_nb = nbformat.read(root / "autograded" / "tuned" / "05_training" / "05_training.ipynb",
                              as_version=4)
    outputs = str(by_id(graded_nb)["check_train"].outputs)
    assert outputs.count("✓ train is correct") == 2  # the visible check and the hidden one on the cliff
    assert "ExerciseError" in outputs and "shape (16, 4)" in outputs  # then the slippery lake


class Names(dict):
    """A namespace in which a name neither given nor built in is a stand-in (the learner's functions)."""

    def __missing__(self, name):
        import builtins

        return getattr(builtins, name, name)


def hidden_calls(source):
    """(checker, seed, arguments) of every checker call the hidden region of a test cell makes."""
    hidden = source.split("### BEGIN HIDDEN TESTS")[1].split("### END HIDDEN TESTS")[0]
    calls = []
    names = Names({check: (lambda *args, seed=0, check=check, **_: calls.append((check, seed, args)))
                   for check in course.POINTS}, Config=Config, config=Config(n_training_episodes=500))
    exec(hidden, {}, names)
    return calls


def test_every_hidden_test_calls_its_checkers_on_several_other_case_sets_and_trains_elsewhere():
    for name in course.assignments():
        for cell in course.source_notebook(name).cells:
            if not cell.metadata["nbgrader"]["grade"]:
                continue
            calls = hidden_calls(cell.source)
            for check in course.checkers_called(cell.source):
                seeds = {seed for called, seed, _ in calls if called == check}
                assert len(seeds) >= 2 and 0 not in seeds, (name, check, seeds)
            worlds = {args[1].env_id for called, _, args in calls if called == "check_train"}
            assert "check_train" not in course.checkers_called(cell.source) or len(worlds) >= 3, worlds


@pytest.mark.parametrize("guide", ["docs/instructors.md", "README.md"])
def test_the_instructors_guide_gives_the_points_nbgrader_exports(graded, guide):
    import re

    _, names, rows = graded
    text = (ROOT / guide).read_text()
    table = {name: float(points)
             for name, points in re.findall(r"^ *\| `(\w+)` \|.*\| (\d+) \|$", text, re.M)}
    assert {name: table.get(name) for name in names} == {
        name: float(rows[("solved", name)]["max_score"]) for name in names}
    total = re.search(r"Points \((\d+) in all", text)
    if total:
        assert float(total.group(1)) == sum(table[name] for name in names)
