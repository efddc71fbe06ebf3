"""Binder's configuration (binder/, read by repo2docker) as far as it can be checked here: the
files parse, every requirement is pinned to one version inside the package's own ranges, nothing
but what the lessons need is installed, and the install line repo2docker runs gives, in a fresh
venv, exactly those versions and an environment where the first chapter runs from top to bottom."""

import json
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.specifiers import SpecifierSet
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
BINDER = ROOT / "binder"
# What repo2docker's Python build pack runs for a binder/requirements.txt, from the repository root
# (it adds --no-cache-dir; here pip may reuse its cache, which changes no resolution).
INSTALL = ["-m", "pip", "install", "-r", "binder/requirements.txt"]
FIRST_CHAPTER = sorted((ROOT / "notebooks").glob("01_*.ipynb"))[0].relative_to(ROOT).as_posix()
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
INTERFACE = {"jupyterlab", "ipykernel"}
"""Beyond the package's own dependencies, what a learner on Binder needs: the notebook interface
the badge opens and the kernel it runs the lessons in."""


def requirement_lines(path):
    lines = [line.split("#", 1)[0].strip() for line in path.read_text().splitlines()]
    return [line for line in lines if line]


def pins():
    """binder/requirements.txt as {name: (requirement, version)}, and whether it ends with `.`."""
    lines = requirement_lines(BINDER / "requirements.txt")
    found = {}
    for line in lines[:-1]:
        requirement = Requirement(line)  # raises on a line pip could not read
        (spec,) = requirement.specifier  # one specifier a line...
        assert spec.operator == "==", line  # ...and it is a pin
        found[canonicalize_name(requirement.name)] = (requirement, spec.version)
    return found, lines[-1] == "."


def test_binder_files_parse_and_name_what_exists():
    assert sorted(p.name for p in BINDER.iterdir()) == ["requirements.txt", "runtime.txt"]
    found, helpers_last = pins()
    assert helpers_last, "the course's own helpers (`.`, from the repository root) come last"
    assert (ROOT / "pyproject.toml").exists()  # what `.` installs, from the repository root


def test_binder_pins_what_the_lessons_need_inside_the_packages_ranges_and_nothing_else():
    found, _ = pins()
    wanted = {}
    for line in PYPROJECT["dependencies"] + PYPROJECT["optional-dependencies"]["toy-text"]:
        requirement = Requirement(line)
        wanted.setdefault(canonicalize_name(requirement.name), []).append(requirement)
    for name, requirements in wanted.items():
        assert name in found, f"{name} is not pinned"
        for requirement in requirements:
            assert requirement.specifier.contains(found[name][1]), (name, found[name][1])
            assert requirement.extras <= found[name][0].extras, (name, requirement.extras)
    # gymnasium's toy-text extra brings pygame-ce: its version is pinned too
    extra = set(found) - set(wanted) - INTERFACE
    assert extra == {"pygame-ce"}, extra
    assert INTERFACE <= set(found)
    dev_only = {canonicalize_name(Requirement(line).name)
                for line in requirement_lines(ROOT / "requirements-dev.txt") if not line.startswith("-r")}
    assert not dev_only & set(found), "no test tools on Binder"


def test_the_runtime_is_a_python_the_package_supports():
    runtime = (BINDER / "runtime.txt").read_text().strip()
    match = re.fullmatch(r"python-(3\.\d+)", runtime)
    assert match, runtime
    requires = PYPROJECT["requires-python"]
    assert SpecifierSet(requires).contains(f"{match.group(1)}.0")


def test_the_install_line_gives_a_course_that_runs_in_a_fresh_venv(tmp_path):
    repo = tmp_path / "repo"  # a copy: building the package never writes into the work tree
    # what a clone holds: not the runs and W&B files the lessons write while other tests run them
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info", "runs", "wandb", ".ipynb_checkpoints")
    repo.mkdir()
    for name in ("pyproject.toml", "README.md"):  # Binder's line needs no other requirements file
        shutil.copy2(ROOT / name, repo / name)
    for folder in ("binder", "qlearn_helpers", "notebooks"):
        shutil.copytree(ROOT / folder, repo / folder, ignore=ignore)
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    python = str(venv / "bin" / "python")
    proc = subprocess.run([python, *INSTALL], cwd=repo, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]

    smoke = ("import qlearn_helpers, pygame\n"
             "from qlearn_helpers import make_env\n"
             "from qlearn_helpers.command.sweeps import sweep_config\n"
             "assert 'qlearn_helpers' in sweep_config()\n"
             "assert qlearn_helpers.__file__.startswith(sys.prefix), qlearn_helpers.__file__\n"
             "env = make_env('CliffWalking-v1', render_mode='rgb_array'); env.reset(seed=0)\n"
             "height, width, colours = env.render().shape\n"
             "assert colours == 3 and width == 3 * height > 0, (height, width)  # the 4 x 12 grid\n")
    proc = subprocess.run([python, "-c", "import sys\n" + smoke], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    lab = subprocess.run([str(venv / "bin" / "jupyter-lab"), "--version"], capture_output=True,
                         text=True, timeout=120)
    assert lab.returncode == 0 and lab.stdout.strip() == pins()[0]["jupyterlab"][1], lab.stderr
    # pip installed exactly the pinned versions, and they agree with each other
    listed = subprocess.run([python, "-m", "pip", "list", "--format", "json"], capture_output=True,
                            text=True, timeout=120, check=True)
    installed = {canonicalize_name(p["name"]): p["version"] for p in json.loads(listed.stdout)}
    assert {name: installed.get(name) for name in pins()[0]} == {n: v for n, (_, v) in pins()[0].items()}
    check = subprocess.run([python, "-m", "pip", "check"], capture_output=True, text=True, timeout=120)
    assert check.returncode == 0, check.stdout
    for tool in ("pytest", "nbval", "playwright", "sphinx", "nbgrader", "ruff"):
        assert canonicalize_name(tool) not in installed, f"{tool} is a test tool, not for Binder"
    run = subprocess.run([python, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute",
                          "--output", str(tmp_path / "ran.ipynb"), FIRST_CHAPTER],
                         cwd=repo, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]
