"""tools/nbgrader_course.py writes only into a course directory it owns and never loses a file."""

import json
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "nbgrader_course.py"
sys.path.insert(0, str(ROOT / "tools"))
import nbgrader_course as course  # noqa: E402


def run_tool(*args, cwd=ROOT, limit=None):
    """The tool as a command; limit caps the size of each file it may write (a disk that fills up)."""
    code = "import runpy, sys\n"
    if limit:
        code += ("import resource, signal\nsignal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
                 f"resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, {limit}))\n")
    code += f"sys.argv = [{str(TOOL)!r}, *{list(args)!r}]\n"
    code += f"runpy.run_path({str(TOOL)!r}, run_name='__main__')\n"
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, timeout=300)


def one_line_refusal(proc, *words):
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    for word in words:
        assert word in proc.stderr, proc.stderr


def test_a_new_folder_gets_every_assignment_and_the_marker_lists_them(tmp_path):
    out = tmp_path / "course"
    proc = run_tool("--out", str(out))
    assert proc.returncode == 0, proc.stderr
    names = course.assignments()
    marker = json.loads((out / course.MARKER).read_text())
    assert sorted(marker) == sorted(f"source/{n}/{n}.ipynb" for n in names)
    for rel, sha in marker.items():
        assert course.digest((out / rel).read_bytes()) == sha
        nbformat.validate(nbformat.read(out / rel, as_version=4))
    assert (out / "nbgrader_config.py").is_file() and not list(out.rglob("*.partial"))
    assert "(1 point)" in proc.stdout and "(1 points)" not in proc.stdout


def test_writing_again_keeps_what_the_instructor_made(tmp_path):
    out = tmp_path / "course"
    assert run_tool("--out", str(out)).returncode == 0
    (out / "gradebook.db").write_bytes(b"the class's grades")
    (out / "source" / "02_q_table" / "data.csv").write_text("the instructor's own file")
    (out / "nbgrader_config.py").write_text("# the instructor's settings\n")
    assert run_tool("--out", str(out)).returncode == 0  # its own files, unchanged: rewritten
    assert (out / "gradebook.db").read_bytes() == b"the class's grades"
    assert (out / "source" / "02_q_table" / "data.csv").read_text() == "the instructor's own file"
    assert (out / "nbgrader_config.py").read_text() == "# the instructor's settings\n"
    edited = out / "source" / "05_training" / "05_training.ipynb"
    edited.write_text(edited.read_text().replace('"points": 3', '"points": 4'))
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    one_line_refusal(run_tool("--out", str(out)), "05_training.ipynb was changed since this tool wrote it")
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


@pytest.mark.parametrize("kind", ["file", "foreign folder", "current folder", "empty name", "cannot create"])
def test_a_place_the_tool_does_not_own_is_refused_and_left_untouched(tmp_path, kind):
    place, cwd = tmp_path / "place", tmp_path
    if kind == "file":
        place.write_text("mine")
        words = ("is not a folder",)
    elif kind == "foreign folder":
        place.mkdir()
        (place / "notes.txt").write_text("mine")
        words = ("holds files this tool did not write", course.MARKER)
    elif kind == "current folder":
        place.mkdir()
        (place / "notes.txt").write_text("mine")
        cwd, words = place, ("is the current folder",)
    elif kind == "empty name":
        place.mkdir()
        (place / "notes.txt").write_text("mine")
        cwd, words = place, ("--out names the course directory",)
    else:
        place, words = Path("/proc/qlearn-course/x"), ("cannot write",)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    arg = "" if kind == "empty name" else ("." if kind == "current folder" else str(place))
    one_line_refusal(run_tool("--out", arg, cwd=cwd), *words)
    assert sorted(p.name for p in tmp_path.rglob("*")) == before


def test_a_disk_that_fills_up_leaves_no_half_written_notebook(tmp_path):
    out = tmp_path / "course"
    sizes = sorted(len(nbformat.writes(course.source_notebook(n))) for n in course.assignments())
    proc = run_tool("--out", str(out), limit=sizes[-1] - 1)  # the largest notebook does not fit
    one_line_refusal(proc, "cannot write", "File too large")
    assert not list(out.rglob("*.partial"))
    marker = json.loads((out / course.MARKER).read_text())
    for rel, sha in marker.items():  # what it wrote is whole, and the marker says so
        assert course.digest((out / rel).read_bytes()) == sha
    assert len(marker) < len(course.assignments())
    assert run_tool("--out", str(out)).returncode == 0  # room again: the next run completes it
    assert len(json.loads((out / course.MARKER).read_text())) == len(course.assignments())
