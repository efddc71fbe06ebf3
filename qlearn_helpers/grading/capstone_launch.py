"""Starting the capstone's grading processes: fresh Pythons that nothing in the learner's kernel reaches.

Only the standard library is imported here, so that a grading process starts its helper (which
trains half the runs on a second processor) before it spends time importing numpy.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

KEPT_ENVIRONMENT = ("PATH", "HOME", "TMPDIR", "TEMP", "TMP", "SYSTEMROOT", "LANG")
"""The only environment variables a grading process sees."""
BOOTSTRAP = """import os, sys, types
root = sys.argv.pop(1)
sys.path.insert(0, root)
# The grading package's __init__ imports every checker; a grading process needs four modules.
grading = types.ModuleType("qlearn_helpers.grading")
grading.__path__ = [os.path.join(root, "qlearn_helpers", "grading")]
sys.modules["qlearn_helpers.grading"] = grading
from qlearn_helpers.grading.capstone_launch import main
main(sys.argv)
"""
"""What a grading process runs. With -E and -P, Python ignores PYTHON* variables and leaves the
working directory off sys.path: a numpy.py or sitecustomize.py of the learner's shadows nothing."""


def launch(request: dict) -> subprocess.Popen:
    """A fresh process answering request: Python isolated, this very copy of the package, its own session."""
    root = str(Path(__file__).resolve().parents[2])
    environment = {k: os.environ[k] for k in KEPT_ENVIRONMENT if k in os.environ}
    return subprocess.Popen([sys.executable, "-E", "-P", "-c", BOOTSTRAP, root, json.dumps(request)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env=environment, start_new_session=os.name == "posix")


def stop(process: subprocess.Popen) -> None:
    """End process and any helper it started (they share its session)."""
    if process.poll() is None:
        try:
            os.killpg(process.pid, 9) if os.name == "posix" else process.kill()
        except (ProcessLookupError, PermissionError):
            pass
        process.wait()


def processors() -> int:
    """The processors this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def main(argv: list[str]) -> None:
    """Answer the request in argv[1] with one line of JSON: a grade, a helper's runs, or {"error": ...}."""
    request = json.loads(argv[1])
    helper = None
    if "part" not in request and processors() > 1:
        helper = launch({**request, "part": "odd"})  # it trains runs 1, 3, ... while this one imports
    try:
        from .capstone_worker import answer

        print(json.dumps(answer(request, helper)))
    finally:
        if helper:
            stop(helper)
