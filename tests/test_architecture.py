"""The package's shape (docs/architecture.md): no part imports a part above it, and the core stays small."""

import ast
import inspect
from pathlib import Path

import pytest

import qlearn_helpers

PACKAGE = Path(qlearn_helpers.__file__).parent
LEVELS = {"core": 0, "course": 1, "command": 2, "grading": 3}
"""Each part and its floor: a module may import from its own floor and the floors below."""


def part(module):
    """'core', 'course', 'command' or 'grading' for a dotted module name inside the package."""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 and parts[1] in LEVELS else "core"


def modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        yield ".".join(rel.parts), path


def imports(name, path):
    """The package's own modules that a module imports (absolute names)."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("qlearn_helpers"):
                found.add(target)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("qlearn_helpers")}
    return found


@pytest.mark.parametrize("name, path", list(modules()), ids=lambda x: str(x) if isinstance(x, str) else "")
def test_no_module_imports_a_part_above_its_own(name, path):
    if name == "qlearn_helpers.__main__":
        return  # the command's entry point: it starts command/ by design
    mine = LEVELS[part(name)]
    above = sorted(t for t in imports(name, path) if LEVELS[part(t)] > mine)
    assert not above, f"{name} ({part(name)}) imports {above}, which sit above it"


def test_the_check_itself_sees_an_import_that_reaches_up(tmp_path):
    bad = tmp_path / "tabular.py"
    bad.write_text("from .grading.checks import check_train\n")
    reached = imports("qlearn_helpers.tabular", bad)
    assert reached == {"qlearn_helpers.grading.checks"} and part(next(iter(reached))) == "grading"


def test_the_files_a_learner_reads_for_the_exercises_functions_are_short():
    from qlearn_helpers import (
        decay_epsilon,
        epsilon_greedy,
        evaluate_agent,
        initialize_q_table,
        q_learning_update,
        train,
    )

    files = {inspect.getsourcefile(f) for f in (initialize_q_table, epsilon_greedy, decay_epsilon,
                                                 q_learning_update, train, evaluate_agent)}
    lines = sum(len(Path(f).read_text().splitlines()) for f in files)
    assert lines <= 400, f"{lines} lines in {sorted(Path(f).name for f in files)}"


def test_train_reads_like_the_lessons_box():
    from qlearn_helpers import train

    function = ast.parse(inspect.getsource(train)).body[0]
    body = function.body[1:]  # after the docstring
    lines = body[-1].end_lineno - body[0].lineno + 1
    assert lines <= 35, f"train() has {lines} lines of body"
    loops = [n for n in ast.walk(function) if isinstance(n, (ast.For, ast.While))]
    assert len(loops) == 2, "one loop over episodes, one over steps"


def test_the_grading_wing_names_no_file_of_another_module():
    for path in (PACKAGE / "grading").glob("*.py"):
        strings = [n.value for n in ast.walk(ast.parse(path.read_text()))
                   if isinstance(n, ast.Constant) and isinstance(n.value, str)]
        named = [s for s in strings if s.endswith(".py") and "/" not in s and " " not in s]
        assert not named, f"{path.name} names module files {named}"
