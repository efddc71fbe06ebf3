"""Write down which Python, Gymnasium, NumPy and W&B the course last passed its tests with.

    python tools/tested_with.py        # `make test` runs it after every test has passed

It reads the versions from the environment it runs in (the one the tests just ran in) and writes
docs/tested_with.json, which the website prints at the foot of every page, and the README's line
between its tested-with markers. Nothing here is typed by hand.
"""

from __future__ import annotations

import argparse
import json
import platform
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STAMP = ROOT / "docs" / "tested_with.json"
PACKAGES = {"gymnasium": "Gymnasium", "numpy": "NumPy", "wandb": "W&B"}
"""Distribution name -> the name a reader knows it by, in the order the stamp lists them."""
README_START, README_END = "<!-- tested-with:start -->", "<!-- tested-with:end -->"


def current():
    """The versions of this interpreter and of PACKAGES, as installed here."""
    return {"python": platform.python_version(), **{name: version(name) for name in PACKAGES}}


def sentence(stamp):
    """The stamp as one sentence: "Last tested with Python 3.11.7, Gymnasium 1.4.0, ..."."""
    names = [f"Python {stamp['python']}"] + [f"{label} {stamp[name]}" for name, label in PACKAGES.items()]
    return f"Last tested with {', '.join(names[:-1])} and {names[-1]}."


def readme_with_stamp(readme, stamp):
    """README text with the sentence between its markers replaced."""
    start, end = readme.index(README_START) + len(README_START), readme.index(README_END)
    return readme[:start] + sentence(stamp) + readme[end:]


def write(stamp_path=STAMP, readme_path=ROOT / "README.md"):
    """Write the stamp file and the README's line from this environment; return the stamp."""
    stamp = current()
    Path(stamp_path).write_text(json.dumps(stamp, indent=2) + "\n")
    readme = Path(readme_path)
    readme.write_text(readme_with_stamp(readme.read_text(), stamp))
    return stamp


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Record the versions the tests passed with.")
    parser.parse_args()
    print(sentence(write()))
