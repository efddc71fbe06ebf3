"""One source of truth: paired twins agree, exercises are what the tool makes, headers are current,
and a blank exercise can never pass."""

import sys
from pathlib import Path

import jupytext
import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import build_notebooks as build  # noqa: E402

IPYNBS = sorted(p.relative_to(ROOT) for d in ("notebooks", "solutions", "exercises")
                for p in (ROOT / d).glob("*.ipynb"))
SOLUTIONS = sorted((ROOT / "solutions").glob("*.py"))


def cells(nb):
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


def test_every_chapter_is_there():
    names = {p.name for p in IPYNBS}
    for chapter in ("01_environment", "02_q_table", "03_epsilon_greedy", "04_training", "05_evaluation"):
        assert f"{chapter}.ipynb" in names
    assert {p.stem for p in SOLUTIONS} == {p.stem for p in (ROOT / "exercises").glob("*.py")}


@pytest.mark.parametrize("rel", IPYNBS, ids=str)
def test_ipynb_and_py_twins_are_in_sync(rel):
    twin = ROOT / rel.with_suffix(".py")
    assert twin.exists(), f"{rel} has no py:percent twin"
    assert cells(nbformat.read(ROOT / rel, as_version=4)) == cells(jupytext.read(twin)), (
        f"{rel} and its .py differ: run `make notebooks`")


@pytest.mark.parametrize("rel", IPYNBS, ids=str)
def test_header_is_the_current_badge_and_setup(rel):
    nb = nbformat.read(ROOT / rel, as_version=4)
    assert cells(nb)[:2] == [(c.cell_type, c.source.strip()) for c in build.header_cells(rel)]
    assert sum(build.is_header(c) for c in nb.cells) == 2, "the header must appear once"
    assert build.colab_url(rel).endswith(rel.as_posix())


@pytest.mark.parametrize("solution", SOLUTIONS, ids=lambda p: p.name)
def test_exercises_are_generated_from_solutions(solution):
    target = Path("exercises") / solution.with_suffix(".ipynb").name
    expected = cells(build.exercise_from(jupytext.read(solution), target))
    assert cells(jupytext.read(ROOT / target.with_suffix(".py"))) == expected, "run `make notebooks`"
    assert cells(nbformat.read(ROOT / target, as_version=4)) == expected, "run `make notebooks`"
    assert "BEGIN SOLUTION" not in str(expected) and "raise NotImplementedError" in str(expected)


def test_strip_solutions_keeps_the_indentation():
    source = "def f():\n    x = 1\n    ### BEGIN SOLUTION\n    return x\n    ### END SOLUTION\n"
    assert build.strip_solutions(source) == (
        "def f():\n    x = 1\n    # YOUR CODE HERE\n    raise NotImplementedError\n")


@pytest.mark.parametrize("rel", IPYNBS, ids=str)
def test_no_notebook_logs_in_or_waits_for_input(rel):
    text = (ROOT / rel.with_suffix(".py")).read_text()
    assert "wandb.login" not in text and "input(" not in text


@pytest.mark.parametrize("rel", [r for r in IPYNBS if r.parts[0] != "exercises"], ids=str)
def test_lessons_and_solutions_are_committed_with_outputs_and_no_errors(rel):
    nb = nbformat.read(ROOT / rel, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code" and c.source.strip()][1:]  # after set-up
    assert all(c.execution_count for c in code), f"{rel}: run `make notebooks` to store outputs"
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]


@pytest.mark.parametrize("rel", [r for r in IPYNBS if r.parts[0] == "exercises"], ids=str)
def test_exercises_ship_without_outputs(rel):
    nb = nbformat.read(ROOT / rel, as_version=4)
    assert not [c for c in nb.cells if c.cell_type == "code" and c.outputs]


@pytest.mark.parametrize("rel", [r for r in IPYNBS if r.parts[0] == "exercises"], ids=str)
def test_a_blank_exercise_fails_every_check_with_the_friendly_message(rel, tmp_path):
    from nbclient import NotebookClient

    nb = nbformat.read(ROOT / rel, as_version=4)
    NotebookClient(nb, timeout=300, kernel_name="python3", allow_errors=True,
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    checks = [c for c in nb.cells if c.cell_type == "code" and "check_" in c.source
              and not c.source.lstrip().startswith(("import", "from"))]
    assert checks, f"{rel} has no check cell"
    for cell in checks:
        errors = [o for o in cell.outputs if o.output_type == "error"]
        assert errors and errors[0].ename == "ExerciseError", cell.source
        assert "not written yet" in errors[0].evalue
        assert len(errors[0].traceback) == 1, "one short message, not a traceback"
    assert "✓" not in str([c.outputs for c in nb.cells if c.cell_type == "code"])


def test_readme_chapter_table_is_current():
    readme = (ROOT / "README.md").read_text()
    assert build.readme_with_chapters(readme) == readme, "run `make notebooks`"


def test_the_repository_is_named_the_same_everywhere():
    import re

    named = re.findall(r"github(?:\.com)?/([\w.-]+/[\w.-]+?)(?:/blob|@|\.git|\"|\)|/?\s)",
                       (ROOT / "README.md").read_text())
    assert len(named) > 10  # the Colab badges and the pip line
    assert set(named) == {build.REPO}


def checked_cells(nb):
    """Code cells nbval will compare (its own marker parser: the marker must be a whole line)."""
    from nbval.plugin import find_comment_markers

    return [c for c in nb.cells if c.cell_type == "code"
            and ("check", True) in find_comment_markers(c.source)]


def test_the_outputs_that_matter_are_really_checked_by_nbval():
    for rel in [r for r in IPYNBS if r.parts[0] != "exercises"]:
        nb = nbformat.read(ROOT / rel, as_version=4)
        inline = [c for c in nb.cells if "NBVAL_CHECK_OUTPUT" in c.source and c not in checked_cells(nb)]
        assert not inline, f"{rel}: a marker nbval cannot see (it must stand on its own line)"
    evaluation = checked_cells(nbformat.read(ROOT / "solutions/05_evaluation.ipynb", as_version=4))
    assert any("mean_reward=-13.0 ± 0.0" in str(c.outputs) for c in evaluation)


def test_nbval_fails_when_a_checked_output_changes(tmp_path):
    import subprocess

    text = (ROOT / "solutions/05_evaluation.ipynb").read_text()
    assert "mean_reward=-13.0 ± 0.0" in text
    changed = text.replace("mean_reward=-13.0 ± 0.0", "mean_reward=-12.0 ± 0.0")
    (tmp_path / "changed.ipynb").write_text(changed)
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval-lax",
                           "--nbval-current-env", "changed.ipynb"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 1 and "mean_reward=-13.0" in proc.stdout, proc.stdout[-2000:]
