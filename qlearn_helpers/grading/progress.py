"""Your progress through the course, kept in a small file on your own machine (nothing goes online).

Each checker that passes records it, the last cell of each chapter records the chapter as read,
and the capstone records its grade. `show_progress()` draws all of it as one table, the same in
JupyterLab and Colab (plain HTML, no widget); `reset_progress()` starts again.

The file is `qlearn_progress.json` in the course folder: the folder above `notebooks/`,
`exercises/` or `solutions/` when a notebook runs there (a clone), else the folder the notebook
runs in (Colab's /content). QLEARN_PROGRESS names another file.
"""

from __future__ import annotations

import contextlib
import html
import json
import os
import time
from pathlib import Path

FILE_NAME = "qlearn_progress.json"

EXERCISES = {
    "02_q_table": ("initialize_q_table",),
    "03_epsilon_greedy": ("epsilon_greedy", "decay_epsilon"),
    "04_values": ("td0_prediction",),
    "05_training": ("q_learning_update", "train"),
    "06_evaluation": ("evaluate_agent",),
    "07_sarsa": ("sarsa_update",),
    "08_frozen_lake": ("calm_lake", "slippery_lake"),
    "10_double_q_learning": ("double_q_learning_update",),
}
"""Exercise -> the names its checks print when they pass ("✓ train is correct"), in order."""
CAPSTONE_WORLDS = ("FrozenLake8x8", "Taxi")


def progress_file() -> Path:
    """Where the progress is kept (see the module's docstring)."""
    if os.environ.get("QLEARN_PROGRESS"):
        return Path(os.environ["QLEARN_PROGRESS"])
    here = Path.cwd()
    folder = here.parent if here.name in ("notebooks", "exercises", "solutions") else here
    return folder / FILE_NAME


def load() -> dict:
    """What was recorded so far: {"read": {...}, "passed": {...}, "capstone": {...}}."""
    try:
        data = json.loads(progress_file().read_text(encoding="utf-8"))
    except (OSError, ValueError):
        data = {}
    if not isinstance(data, dict):
        data = {}
    return {key: data.get(key) if isinstance(data.get(key), dict) else {}
            for key in ("read", "passed", "capstone")}


def _save(data):
    """Write the file atomically; a folder that cannot be written costs the record, never the check."""
    path = progress_file()
    partial = path.with_name(f".{path.name}.{os.getpid()}.partial")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        partial.write_text(json.dumps(data, indent=1, sort_keys=True), encoding="utf-8")
        os.replace(partial, path)
    except OSError:
        with contextlib.suppress(OSError):
            partial.unlink(missing_ok=True)


@contextlib.contextmanager
def _locked():
    """One writer at a time (two notebooks may check at once): a lock file beside the record."""
    try:
        import fcntl
    except ImportError:  # Windows: no lock, a rare lost record at worst
        yield
        return
    path = progress_file()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        lock = open(path.with_name(f".{path.name}.lock"), "a")  # noqa: SIM115 - held while the block runs
    except OSError:
        yield
        return
    with lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _record(kind, key, value):
    with _locked():
        data = load()
        data[kind][key] = value
        _save(data)


def record_pass(name: str) -> None:
    """A check of `name` passed (the checkers call this)."""
    _record("passed", name, time.strftime("%Y-%m-%d %H:%M"))


def record_capstone(world: str, share: float, passed: bool) -> None:
    """The capstone's grade of one world (check_capstone calls this)."""
    _record("capstone", world, {"share": float(share), "passed": bool(passed)})


class Progress:
    """The progress table: shown as HTML in a notebook, as text elsewhere."""

    def __init__(self, data: dict, chapters: list[str]):
        self.data, self.chapters = data, chapters

    def rows(self) -> list[tuple[str, str]]:
        read, passed, capstone = self.data["read"], self.data["passed"], self.data["capstone"]
        rows = [("chapters read", f"{sum(c in read for c in self.chapters)} of {len(self.chapters)}: "
                 + " ".join(("✓ " if c in read else "· ") + c[:2] for c in self.chapters))]
        for exercise, names in EXERCISES.items():
            done = [n for n in names if n in passed]
            marks = ", ".join(("✓ " if n in passed else "· ") + n for n in names)  # · not yet
            rows.append((f"exercise {exercise}", f"{len(done)} of {len(names)} checks passed: {marks}"))
        for world in CAPSTONE_WORLDS:
            grade = capstone.get(world)
            rows.append((f"capstone, {world}", "not graded yet" if not grade else
                         f"{100 * grade['share']:.1f} % of the best possible, "
                         f"{'passed' if grade['passed'] else 'not passed yet'}"))
        return rows

    def __repr__(self):
        return "\n".join(f"{what:32} {how}" for what, how in self.rows())

    def _repr_html_(self):
        cells = "".join(f"<tr><td style='text-align:left'>{html.escape(what)}</td>"
                        f"<td style='text-align:left'>{html.escape(how)}</td></tr>"
                        for what, how in self.rows())
        return (f"<table><caption style='text-align:left'><b>Your progress</b> "
                f"(on this machine only; progress_file() says where)</caption>{cells}</table>")


def show_progress(read: str | None = None) -> Progress:
    """The progress table; with read="NN_name", first record that chapter as read."""
    from ..errors import QLearnError
    from .quiz import chapters

    if read is not None:
        if read not in chapters():
            raise QLearnError(f"read must be a chapter, one of {', '.join(chapters())}; got {read!r}")
        _record("read", read, time.strftime("%Y-%m-%d %H:%M"))
    return Progress(load(), chapters())


def reset_progress() -> None:
    """Forget everything recorded: removes the progress file and its lock (and nothing else)."""
    path = progress_file()
    for file in (path, path.with_name(f".{path.name}.lock")):
        with contextlib.suppress(FileNotFoundError):
            file.unlink()
