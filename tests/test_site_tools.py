"""The site's tools away from the browser: where tools/build_site.py may write (real folders, the
real command), the chapter times of tools/build_notebooks.py, the version stamp of
tools/tested_with.py."""

import json
import os
import re
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

import nbformat
import pytest
from packaging.requirements import Requirement
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
import build_notebooks as build  # noqa: E402
import build_site  # noqa: E402
import tested_with  # noqa: E402

TOOL = ROOT / "tools" / "build_site.py"


def run_tool(out, cwd):
    return subprocess.run([sys.executable, str(TOOL), "--out", str(out)], cwd=cwd,
                          capture_output=True, text=True, timeout=600)


def snapshot(folder):
    """Every path under folder with its bytes (folders as None): what 'untouched' compares."""
    return {p.relative_to(folder): None if p.is_dir() else p.read_bytes()
            for p in sorted(Path(folder).rglob("*"))}


def assert_refused(proc, *words):
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("build_site.py: "), proc.stderr
    for word in words:
        assert word in lines[0]
    assert proc.stdout == ""


# --- --out: only a folder the tool owns --------------------------------------------------------

def test_a_folder_with_files_of_its_own_is_refused_and_left_untouched(tmp_path):
    docs = tmp_path / "docs"  # like `--out docs` in a clone: the guide and the screenshots
    (docs / "screenshots").mkdir(parents=True)
    (docs / "instructors.md").write_text("# For instructors\n")
    (docs / "screenshots" / "shot.png").write_bytes(b"\x89PNG not really")
    before = snapshot(tmp_path)
    assert_refused(run_tool("docs", tmp_path), "docs", build_site.MARKER)
    assert snapshot(tmp_path) == before  # no docs-src beside it, no temporary folder left either


def test_the_current_folder_is_refused_and_left_untouched(tmp_path):
    (tmp_path / "notes.txt").write_text("mine\n")
    before = snapshot(tmp_path)
    assert_refused(run_tool(".", tmp_path), "current folder")
    assert snapshot(tmp_path) == before


def test_the_current_folder_is_refused_even_when_empty(tmp_path):
    assert_refused(run_tool(".", tmp_path), "current folder")
    assert snapshot(tmp_path) == {}


def test_a_file_is_refused_and_left_untouched(tmp_path):
    (tmp_path / "site").write_text("a file, not a folder\n")
    before = snapshot(tmp_path)
    assert_refused(run_tool("site", tmp_path), "not a folder")
    assert snapshot(tmp_path) == before


def test_a_place_that_cannot_be_written_is_refused(tmp_path):
    if os.geteuid() == 0:  # root writes through permission bits; sysfs takes no new folders
        place = Path("/sys/qlearn-course-site")
        assert not place.exists()
    else:
        locked = tmp_path / "locked"
        locked.mkdir(mode=0o555)
        place = locked / "site"
    assert_refused(run_tool(place, tmp_path), "cannot")
    assert not place.exists()


def test_a_folder_under_a_file_is_refused(tmp_path):
    (tmp_path / "a-file").write_text("x\n")
    assert_refused(run_tool("a-file/site", tmp_path), "cannot create")


def test_a_marker_without_a_folder_around_it_is_not_enough(tmp_path, monkeypatch):
    """The marker is a file the tool wrote; a folder named like it does not count."""
    out = tmp_path / "site"
    (out / build_site.MARKER).mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(build_site.Refused):
        build_site.check_out("site")


@pytest.mark.slow
def test_a_build_into_a_new_folder_then_again_replaces_its_own_output_whole(tmp_path):
    out = tmp_path / "made" / "site"  # its parent does not exist yet either
    first = run_tool(out, tmp_path)
    assert first.returncode == 0, first.stderr
    assert first.stdout.strip() == f"open {out / 'index.html'}"
    assert (out / build_site.MARKER).is_file() and (out / "index.html").is_file()
    assert sorted(p.name for p in out.parent.iterdir()) == ["site"], "no -src or temporary folder beside it"
    (out / "stale.html").write_text("left from an old build\n")  # an old page that no longer exists
    index = (out / "index.html").stat().st_ino

    second = run_tool(out, tmp_path)
    assert second.returncode == 0, second.stderr
    assert not (out / "stale.html").exists(), "the old output is replaced, not merged"
    assert (out / "index.html").stat().st_ino != index and (out / build_site.MARKER).is_file()
    assert sorted(p.name for p in out.parent.iterdir()) == ["site"]


def test_an_empty_folder_is_built_into(tmp_path, monkeypatch):
    """An empty folder is accepted (nothing of anyone's can be lost); the swap puts the new site there."""
    out, new = tmp_path / "empty", tmp_path / "new"
    out.mkdir()
    new.mkdir()
    (new / "index.html").write_text("new\n")
    build_site.swap_in(new, out)
    assert (out / "index.html").read_text() == "new\n" and sorted(new.iterdir()) == []


def test_the_swap_checks_ownership_again_and_leaves_a_folder_that_filled_up_meanwhile(tmp_path):
    out, new = tmp_path / "site", tmp_path / "new"
    out.mkdir()
    new.mkdir()
    (out / "yours.txt").write_text("written while Sphinx ran\n")
    with pytest.raises(build_site.Refused):
        build_site.swap_in(new, out)
    assert (out / "yours.txt").exists() and new.exists()


# --- Chapter times -------------------------------------------------------------------------------

def notebook(tmp_path, markdown, stamps):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell(text) for text in markdown]
    for stamp in stamps:
        cell = nbformat.v4.new_code_cell("pass")
        if stamp:
            start, end = stamp
            cell.metadata["execution"] = {"iopub.execute_input": start, "shell.execute_reply": end}
        nb.cells.append(cell)
    path = tmp_path / "nb.ipynb"
    nbformat.write(nb, path)
    return path


def test_reading_time_counts_the_words_a_reader_reads(tmp_path):
    words = " ".join(["word"] * 500)
    link = "[the glossary](glossary.ipynb#a-very-long-anchor-that-nobody-reads)"
    markdown = [f"# Title\n\n{words}", f"<a id='x'></a> {link} <!-- a comment of many words here -->"]
    path = notebook(tmp_path, markdown, [])
    reading, running = build.chapter_time(path)
    assert reading == round(504 / build.WORDS_PER_MINUTE)  # Title, 500 words, "the glossary"
    assert running == 0.0


def test_running_time_is_the_sum_of_the_cells_recorded_times(tmp_path):
    stamps = [("2026-01-01T10:00:00.000000Z", "2026-01-01T10:00:01.500000Z"),
              ("2026-01-01T10:00:05.000000Z", "2026-01-01T10:00:25.250000Z")]
    assert build.chapter_time(notebook(tmp_path, ["# T"], stamps)) == (1, 21.75)


def test_a_cell_without_a_record_leaves_the_running_time_unmeasured(tmp_path):
    stamps = [("2026-01-01T10:00:00Z", "2026-01-01T10:00:01Z"), None]
    assert build.chapter_time(notebook(tmp_path, ["# T"], stamps)) == (1, None)
    assert build.time_text(1, None) == "1 min reading, running not measured"


def test_times_are_written_rounded_up():
    assert build.time_text(6, 0.7) == "6 min reading, under 5 s running"
    assert build.time_text(9, 19.3) == "9 min reading, 20 s running"
    assert build.time_text(9, 20.0) == "9 min reading, 20 s running"
    assert build.time_text(2, 55.0) == "2 min reading, 55 s running"
    assert build.time_text(2, 61.0) == "2 min reading, 2 min running"


def test_every_executed_lesson_and_solution_has_a_measured_running_time():
    for folder in ("notebooks", "solutions"):
        for path in sorted((ROOT / folder).glob("*.ipynb")):
            reading, running = build.chapter_time(path)
            assert reading >= 1 and running is not None and running > 0, \
                f"{path.name}: no recorded running time (run `make notebooks`, which executes it)"


def test_the_first_page_lists_every_chapter_with_its_time_and_exercise():
    text = build_site.chapter_list()
    minutes = 0
    for lesson in build.lessons():
        ipynb = lesson.with_suffix(".ipynb")
        assert f"](notebooks/{ipynb.name})**: {build.time_text(*build.chapter_time(ipynb))}." in text
        minutes += build.chapter_time(ipynb)[0]
        exercise = build.exercise_of(lesson)
        if exercise is not None:
            assert f"](exercises/{exercise.name}): {build.time_text(*build.exercise_time(exercise))}." in text
            minutes += build.exercise_time(exercise)[0]
    total = re.search(r"In all: (?:(\d+) h )?(\d+) min of reading and about \d+ min of running\.", text)
    assert total and 60 * int(total.group(1) or 0) + int(total.group(2)) == minutes


# --- The version stamp ---------------------------------------------------------------------------

def test_the_stamp_names_python_gymnasium_numpy_and_wandb_in_real_versions():
    stamp = json.loads(tested_with.STAMP.read_text())
    assert list(stamp) == ["python", "gymnasium", "numpy", "wandb"]
    assert re.fullmatch(r"3\.\d+\.\d+", stamp["python"])
    for name in tested_with.PACKAGES:
        Version(stamp[name])  # raises on anything that is not a version
    # Versions this course can run on: inside the ranges the package asks for.
    wanted = {Requirement(r).name: Requirement(r).specifier for r in (ROOT / "requirements.txt").read_text()
              .splitlines() if r.strip() and not r.startswith("#")}
    for name in tested_with.PACKAGES:
        assert wanted[name].contains(stamp[name]), (name, stamp[name], wanted[name])


def test_the_tool_writes_what_is_installed_here(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text(f"Intro.\n{tested_with.README_START}old line{tested_with.README_END}\nMore.\n")
    stamp = tested_with.write(tmp_path / "tested_with.json", readme)
    assert json.loads((tmp_path / "tested_with.json").read_text()) == stamp
    assert stamp == {"python": ".".join(map(str, sys.version_info[:3])),
                     **{name: version(name) for name in tested_with.PACKAGES}}
    assert readme.read_text() == (f"Intro.\n{tested_with.README_START}{tested_with.sentence(stamp)}"
                                  f"{tested_with.README_END}\nMore.\n")


def test_the_readme_says_what_the_stamp_says():
    stamp = json.loads(tested_with.STAMP.read_text())
    readme = (ROOT / "README.md").read_text()
    assert tested_with.readme_with_stamp(readme, stamp) == readme
    assert tested_with.sentence(stamp) in readme


def test_make_test_writes_the_stamp_only_after_the_tests_passed():
    recipe = (ROOT / "Makefile").read_text().split("\ntest:")[1].split("\n\n")[0]
    lines = [line.strip() for line in recipe.splitlines()[1:]]
    assert lines[0] == "$(PYTEST)" and lines[1].startswith("$(PY) tools/tested_with.py")
