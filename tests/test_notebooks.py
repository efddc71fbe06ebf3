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
    for chapter in ("01_environment", "02_q_table", "03_epsilon_greedy", "05_training", "06_evaluation"):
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
    assert "BEGIN SOLUTION" not in str(expected) and "raise NotImplementedError()" in str(expected)
    assert "HIDDEN TESTS" not in str(expected)


def test_strip_solutions_writes_nbgraders_stub_at_the_indentation():
    source = "def f():\n    x = 1\n    ### BEGIN SOLUTION\n    return x\n    ### END SOLUTION\n"
    assert build.strip_solutions(source) == (
        "def f():\n    x = 1\n    # YOUR CODE HERE\n    raise NotImplementedError()\n")


def test_hidden_tests_are_dropped_with_their_delimiters():
    source = "check_f(f)\n### BEGIN HIDDEN TESTS\ncheck_f(f, seed=7)\n### END HIDDEN TESTS\nprint(1)"
    assert build.strip_hidden_tests(source) == "check_f(f)\nprint(1)"
    assert build.strip_hidden_tests("check_f(f)") == "check_f(f)"


@pytest.mark.parametrize("source", ["### BEGIN SOLUTION\nx = 1", "### BEGIN SOLUTION\n### BEGIN SOLUTION\n"])
def test_a_region_left_open_or_nested_is_refused(source):
    with pytest.raises(ValueError, match="BEGIN SOLUTION"):
        build.strip_solutions(source)


def test_the_colab_setup_prints_one_line_and_installs_quietly(tmp_path):
    """Run the set-up cell as if in Colab, with pip replaced by a recorder."""
    import json
    import subprocess

    setup = build.header_cells("notebooks/x.ipynb")[1].source
    fake = (
        "import json, subprocess, sys, types\n"
        "sys.modules['google.colab'] = types.ModuleType('google.colab')\n"
        "calls = []\n"
        "subprocess.run = lambda args, check: calls.append((args, check))\n"
        + setup + "\n"
        f"open({str(tmp_path / 'calls.json')!r}, 'w').write(json.dumps(calls))\n")
    proc = subprocess.run([sys.executable, "-c", fake], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("\n") == 1 and proc.stdout.startswith("Installing") and proc.stdout.endswith(
        "done.\n"), proc.stdout
    [(args, check)] = json.loads((tmp_path / "calls.json").read_text())
    assert check and args[1:5] == ["-m", "pip", "install", "--quiet"]
    assert args[5] == f"qlearn-course @ git+https://github.com/{build.REPO}@{build.BRANCH}"
    outside = subprocess.run([sys.executable, "-c", setup], capture_output=True, text=True, timeout=60)
    assert outside.returncode == 0 and outside.stdout == "", "outside Colab it does nothing"


def test_the_colab_install_keeps_colabs_pygame(tmp_path):
    """pip's own resolver: installing the package (as the set-up cell does) brings no pygame(-ce)."""
    import json
    import subprocess

    report = tmp_path / "report.json"
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "--dry-run", "--ignore-installed",
                           "--quiet", "--report", str(report), str(ROOT)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    names = {item["metadata"]["name"].lower() for item in json.loads(report.read_text())["install"]}
    assert {"qlearn-course", "gymnasium", "numpy"} <= names
    assert not names & {"pygame", "pygame-ce"}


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


def test_readme_has_no_unfilled_placeholders():
    import re

    readme = (ROOT / "README.md").read_text()
    assert not re.findall(r"@@\w+@@|\bTODO\b|\bTBD\b", readme)


def test_the_repository_is_named_the_same_everywhere():
    import re

    named = re.findall(r"github(?:\.com)?/([\w.-]+/[\w.-]+?)(?:/blob|@|\.git|\"|\)|/?\s)",
                       (ROOT / "README.md").read_text())
    assert len(named) > 10  # the Colab badges and the pip line
    assert set(named) == {build.REPO}


def checked_cells(nb):
    """Code cells nbval will compare, found by nbval's own tag reader."""
    from nbval.plugin import find_metadata_tags

    return [c for c in nb.cells if c.cell_type == "code"
            and ("check", True) in find_metadata_tags(c.metadata)]


def test_the_outputs_that_matter_are_really_checked_by_nbval():
    for rel in IPYNBS:
        nb = nbformat.read(ROOT / rel, as_version=4)
        shown = [c for c in nb.cells if "NBVAL" in c.source]
        assert not shown, f"{rel}: an nbval marker in a cell learners read (use the cell tag)"
        if rel.parts[0] == "exercises":
            assert not checked_cells(nb), f"{rel}: a learner's own outputs cannot be compared"
    evaluation = checked_cells(nbformat.read(ROOT / "solutions/06_evaluation.ipynb", as_version=4))
    assert any("mean_reward=-13.0 ± 0.0" in str(c.outputs) for c in evaluation)
    # The lessons' numbers are compared, not only run.
    lessons = [nbformat.read(ROOT / r, as_version=4) for r in IPYNBS if r.parts[0] == "notebooks"]
    assert sum(len(checked_cells(nb)) for nb in lessons) >= 50


def test_every_check_s_verdict_in_the_solutions_is_compared_by_nbval():
    """The committed checker messages are current: nbval compares every check cell of the solutions."""
    import re

    for rel in [r for r in IPYNBS if r.parts[0] == "solutions"]:
        nb = nbformat.read(ROOT / rel, as_version=4)
        checks = [c for c in nb.cells if c.cell_type == "code"
                  and re.search(r"^(\w+ = )?check_\w+\(", c.source, re.M)]
        assert checks, rel
        assert all(c in checked_cells(nb) for c in checks), f"{rel}: a check cell nbval does not compare"
        assert all("✓" in str(c.outputs) for c in checks), f"{rel}: a check cell without its verdict"


def test_nbval_fails_when_a_checked_output_changes(tmp_path):
    import subprocess

    text = (ROOT / "solutions/06_evaluation.ipynb").read_text()
    assert "mean_reward=-13.0 ± 0.0" in text
    changed = text.replace("mean_reward=-13.0 ± 0.0", "mean_reward=-12.0 ± 0.0")
    (tmp_path / "changed.ipynb").write_text(changed)
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--nbval-lax",
                           "--nbval-current-env", "changed.ipynb"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 1 and "mean_reward=-13.0" in proc.stdout, proc.stdout[-2000:]
