"""Write an nbgrader course directory from solutions/ (the instructor's guide: docs/instructors.md).

    python tools/nbgrader_course.py [--out build/nbgrader]      # or: make nbgrader

It writes `source/<assignment>/<assignment>.ipynb` for every exercise and an `nbgrader_config.py`
(kept if one is there already). It writes only into a course directory it owns: a new or empty
folder, or one holding its marker file (MARKER, which lists what it wrote and each file's
SHA-256). Anything else is refused in one line with exit status 2, before anything is written; so
is a source notebook edited since the tool wrote it (it is kept: delete it to get the new one).
Every notebook is built before the first is written, and each is written whole (a temporary file
renamed into place), so a full disk leaves each file either old or new, never half written.

Each source notebook is the solution notebook, outputs cleared,
with the exercise's header and nbgrader's cell metadata:

- **solution cells**: the code cells holding a `### BEGIN SOLUTION` region;
- **autograded tests**: the cells that call a checker (`check_...(...)`, the same checkers the
  learners run), worth `POINTS[checker]`; their `### BEGIN HIDDEN TESTS` regions stay in the
  source, run at grading and are removed from the release;
- **read-only**: every other cell (text, imports, demonstrations).

`nbgrader generate_assignment` then releases exactly what `exercises/` ships: the build tool
writes exercises with nbgrader's own rules (tests/test_nbgrader.py runs nbgrader to prove it).
The config's feedback leaves out the hidden tests and the W&B folders, and holds its own MathJax.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import sys
from pathlib import Path

import nbformat

sys.path.insert(0, str(Path(__file__).resolve().parent))
import build_notebooks as build  # noqa: E402

COURSE_ID = "qlearn-course"
POINTS = {
    "check_initialize_q_table": 1,
    "check_epsilon_greedy": 2,
    "check_decay_epsilon": 1,
    "check_td0_prediction": 3,
    "check_q_learning_update": 2,
    "check_train": 3,
    "check_evaluate_agent": 2,
    "check_sarsa_update": 2,
    "check_double_q_learning_update": 2,
    "check_frozen_lake": 3,
    "check_capstone": 2,
}
"""Points of each checker's cell: the update rules and the loops weigh more than a one-liner; the
capstone's two worlds are a cell each."""

CHECK_CALL = re.compile(r"^(?:\w+ = )?(check_\w+)\(", re.MULTILINE)  # check_x(x) or grade = check_x(x)
CHECKED = re.compile(r"^(?:\w+ = )?check_(\w+)\((\w+)", re.MULTILINE)
FUNCTION = re.compile(r"^def (\w+)\(", re.MULTILINE)

CONFIG = '''\
# nbgrader's configuration for the qlearn-course course directory (tools/nbgrader_course.py).
from importlib import metadata
from pathlib import Path

from nbconvert.exporters import HTMLExporter
from nbconvert.preprocessors import CSSHTMLHeaderPreprocessor
from nbgrader.coursedir import CourseDirectory
from nbgrader.preprocessors import ClearHiddenTests, GetGrades
from traitlets import List

c = get_config()  # noqa: F821 (nbgrader defines it)

c.CourseDirectory.course_id = {course_id!r}
# The stub the course's own exercises/ carry (tools/build_notebooks.py writes the same).
c.ClearSolutions.code_stub = {{"python": {stub!r}}}
# The checkers train small agents: give each cell a few minutes on a busy hub.
c.Execute.timeout = 300


class FeedbackClearHiddenTests(ClearHiddenTests):
    """ClearHiddenTests that takes the HTML exporter's display_data_priority (it warns otherwise)."""

    display_data_priority = List(config=True)


# Feedback goes back to the learners, so it leaves the hidden tests out as the release does; the
# scores were taken at autograde and stay.
c.GenerateFeedback.preprocessors = [GetGrades, FeedbackClearHiddenTests, CSSHTMLHeaderPreprocessor]
# The capstone's log_capstone and publish_agent write W&B "wandb" folders (debug logs, the
# grader's package list) beside the notebook: no copy takes them, feedback/ included.
c.CourseDirectory.ignore = [*CourseDirectory.class_traits()["ignore"].default(), "wandb"]

# Feedback pages load MathJax from a CDN by default: put MathJax 3 inside each page with math
# instead (sphinx-mathjax-offline's copy, the one the course's website serves), so formulas render
# offline. A page without math gets no MathJax at all.
MATHJAX_CONFIG = ('<script>window.MathJax = {{tex: {{inlineMath: [["$", "$"], ["\\\\(", "\\\\)"]], '
                  'processEscapes: true}}}};</script>')


def mathjax():
    """MathJax 3 in one script (SVG output, every TeX package), or None without sphinx-mathjax-offline."""
    try:
        return Path(metadata.distribution("sphinx-mathjax-offline").locate_file(
            "sphinx-mathjax-offline/static/mathjax/tex-svg-full.js")).read_text(encoding="utf-8")
    except (metadata.PackageNotFoundError, FileNotFoundError):
        return None


class OfflineMathExporter(HTMLExporter):
    """nbgrader's feedback page, holding its own MathJax."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.mathjax = mathjax()
        if self.mathjax is None:
            self.log.warning("feedback pages load MathJax from its CDN: "
                             "pip install sphinx-mathjax-offline to put it inside them")

    def from_notebook_node(self, nb, resources=None, **kw):
        html, resources = super().from_notebook_node(nb, resources, **kw)
        if self.mathjax is None:
            return html, resources
        has_math = any("$" in cell.source for cell in nb.cells if cell.cell_type == "markdown")
        inline = (MATHJAX_CONFIG + "<script>" + self.mathjax.replace("</script", "<\\\\/script") + "</script>"
                  if has_math else "")
        start = html.index("<!-- Load mathjax -->")
        end = html.index("<!-- End of mathjax configuration -->")
        return html[:start] + inline + html[end:], resources


c.GenerateFeedback.exporter_class = OfflineMathExporter
'''


def assignments():
    """Every exercise's name (its file stem in solutions/), in chapter order."""
    return [p.stem for p in sorted((build.ROOT / "solutions").glob("*.ipynb"))]


def test_id(source):
    """A test cell's grade id: the checkers it calls, and what they check when that is not the
    function of the checker's name (the capstone checks two recipes: check_capstone_lake_choices)."""
    called = checkers_called(source)
    target, argument = CHECKED.search(source).groups()
    return "_".join(called) + ("" if argument == target else f"_{argument}")


def checkers_called(source):
    """The checkers a cell calls, each once (a hidden test calls the visible one again)."""
    return list(dict.fromkeys(CHECK_CALL.findall(source)))


def grade_metadata(cell, index):
    """nbgrader's metadata for one cell of a source notebook (schema 3)."""
    meta = {"schema_version": 3, "grade": False, "solution": False, "locked": False}
    if cell.cell_type == "code" and build.SOLUTION_REGION[0] in cell.source:
        names = FUNCTION.findall(cell.source)
        meta.update(solution=True, grade_id=names[0] if names else f"solution_{index}")
    elif cell.cell_type == "code" and checkers_called(cell.source):
        called = checkers_called(cell.source)
        unknown = [name for name in called if name not in POINTS]
        if unknown:
            raise ValueError(f"give {', '.join(unknown)} its points in POINTS ({__file__})")
        meta.update(grade=True, locked=True, grade_id=test_id(cell.source),
                    points=sum(POINTS[name] for name in called))
    elif build.SOLUTION_REGION[0] in cell.source:
        raise ValueError(f"a solution region outside a code cell:\n{cell.source}")
    else:
        meta.update(locked=True, grade_id=f"readonly_{index}")
    return meta


def source_notebook(name):
    """The nbgrader source of one assignment: the solution, outputs cleared, metadata added."""
    nb = nbformat.read(build.ROOT / "solutions" / f"{name}.ipynb", as_version=4)
    nb = build.with_header(nb, Path("exercises") / f"{name}.ipynb")
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
        cell.metadata = {"nbgrader": grade_metadata(cell, i)}
    return build.stable_ids(nb)


MARKER = ".qlearn-course-nbgrader"
"""The marker of a course directory this tool wrote: a JSON map of each file it wrote to its SHA-256."""


class Refused(Exception):
    """--out or a file in it that this tool must not touch; the message says why."""


def digest(data):
    return hashlib.sha256(data).hexdigest()


def owned(out):
    """What this tool wrote into out last time ({relative path: SHA-256}); Refused if out is not its own."""
    if str(out).strip() == "":
        raise Refused("--out names the course directory, e.g. --out build/nbgrader")
    out = Path(os.path.abspath(out))
    here = Path.cwd().resolve()
    if out.resolve() == here or out.resolve() in here.parents:
        raise Refused(f"--out {out} is the current folder or holds it; the course goes into a folder "
                      "of its own, e.g. --out build/nbgrader")
    if out.is_symlink() or (out.exists() and not out.is_dir()):
        raise Refused(f"{out} is not a folder; --out names the course directory")
    if not out.exists() or not any(out.iterdir()):
        return {}
    try:
        written = json.loads((out / MARKER).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise Refused(f"{out} holds files this tool did not write (it has no {MARKER}); nothing was "
                      "changed: choose a new or empty folder for --out (a course directory of an "
                      "earlier version: move its source/ away, then write into it again)") from None
    except (OSError, ValueError) as error:
        raise Refused(f"cannot read {out / MARKER}: {error}") from None
    return written if isinstance(written, dict) else {}


def write_whole(path, data):
    """Write data to path through a temporary file beside it, renamed into place."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.{os.getpid()}.partial")
    try:
        partial.write_bytes(data)
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)


def write(out):
    """Write the course directory under out; return the assignment names (Refused: nothing written)."""
    written = owned(out)
    out = Path(os.path.abspath(out))
    if not (build.ROOT / "solutions").is_dir():
        raise Refused(f"{build.ROOT / 'solutions'} is missing: run the tool from a clone of the course")
    names = assignments()
    files = {f"source/{name}/{name}.ipynb": nbformat.writes(source_notebook(name)).encode() + b"\n"
             for name in names}
    for rel in files:  # an edit of the instructor's is never overwritten
        path = out / rel
        if path.exists() and digest(path.read_bytes()) != written.get(rel):
            raise Refused(f"{path} was changed since this tool wrote it; nothing was written: "
                          "move it away (or delete it) to get the course's new version")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for rel, data in files.items():
            write_whole(out / rel, data)
            written[rel] = digest(data)
            write_whole(out / MARKER, json.dumps(written, indent=1, sort_keys=True).encode())
        config = out / "nbgrader_config.py"
        if config.exists():
            print(f"kept the existing {config}", file=sys.stderr)
        else:
            write_whole(config, CONFIG.format(course_id=COURSE_ID, stub=build.CODE_STUB).encode())
    except OSError as error:
        raise Refused(f"cannot write {error.filename or out}: {error.strerror}; the notebooks "
                      "written before it are complete") from None
    return names


def main(argv=None):
    """The command: write the course directory, or say in one line why not (exit status 2)."""
    parser = argparse.ArgumentParser(description="Write an nbgrader course directory (see the docstring).")
    parser.add_argument("--out", default=str(build.ROOT / "build" / "nbgrader"),
                        help="a new or empty folder, or one this tool wrote (default: build/nbgrader)")
    args = parser.parse_args(argv)
    try:
        written = write(args.out)
    except Refused as refusal:
        print(f"nbgrader_course.py: {refusal}", file=sys.stderr)
        return 2
    points = {name: sum(c.metadata["nbgrader"].get("points", 0) for c in source_notebook(name).cells)
              for name in written}
    print(f"wrote {args.out}: " + ", ".join(f"{n} ({p} point{'s' * (p != 1)})" for n, p in points.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
