"""A run's folder: created new, every file written atomically, summary.json kept up to date."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import signal
from collections.abc import Callable
from datetime import datetime
from pathlib import Path
from typing import Any, BinaryIO

from ..config import Config
from ..errors import QLearnError
from .signals import Signals

STEPS = ("training", "evaluation", "plots", "gif", "wandb")
"""What a run does, in order; summary.json lists those not done."""
ROOM = 250
"""Characters the run's deepest file needs below its folder: W&B's media files reach about 115."""
LONGEST_NAME = ".training_error.png.partial"
"""The longest name the run itself writes in its folder (a plot, under its temporary name)."""


class RunFolder:
    """A new folder for one run, with atomic writes and a summary.json kept up to date."""

    def __init__(self, path: Path, signals: Signals, summary: dict[str, Any]):
        self.path, self.signals, self.summary = path, signals, summary

    @classmethod
    def create(cls, parent: Path, config: Config, algorithm: str, signals: Signals,
               summary: dict[str, Any]) -> RunFolder:
        """Make a folder that did not exist before and check a file can be written in it."""
        env_id = config.env_id.replace("/", "_")
        stem = f"{datetime.now():%Y%m%d-%H%M%S}-{env_id}-{algorithm}-seed{config.seed}"
        try:
            parent.mkdir(parents=True, exist_ok=True)
            for i in range(1, 1000):
                folder = parent / (stem if i == 1 else f"{stem}-{i}")
                try:
                    folder.mkdir()
                except FileExistsError:
                    continue
                run = cls(folder, signals, summary)
                try:
                    _check_room(folder)
                    run.save_summary()
                except (OSError, QLearnError):
                    shutil.rmtree(folder, ignore_errors=True)
                    raise
                return run
        except OSError as err:
            why = _link_problem(parent) or err.strerror or str(err)
            raise QLearnError(f"out: cannot write a run folder in {parent}: {why}") from None
        raise QLearnError(f"out: could not create a new run folder in {parent}")

    def write(self, name: str, write: Callable[[BinaryIO], object]) -> Path:
        """Call write(file) on a temporary file, then rename it to name; returns the path.

        An OSError names the file: "cannot write .../q_table.npy: No space left on device".
        """
        path = self.path / name
        with self.signals.held():
            try:
                path.parent.mkdir(exist_ok=True)  # a name such as agent/q_table.npy
                return write_atomically(path, write)
            except OSError as err:
                raise OSError(err.errno, f"cannot write {path}: {err.strerror or err}") from err

    def write_json(self, name: str, data: object) -> Path:
        return self.write(name, lambda f: f.write(_json(data)))

    def save_summary(self) -> None:
        """Write summary.json; on a full disk, over its last version (whose space is still there)."""
        self.summary["signals"] = [signal.Signals(s).name for s in self.signals.received]
        try:
            self.write_json("summary.json", self.summary)
        except OSError:
            path = self.path / "summary.json"
            if not path.is_file():
                raise
            with self.signals.held(), open(path, "r+b") as file:  # the rename could not happen
                file.write(_json(self.summary))
                file.truncate()

    def done(self, step: str, **fields: object) -> None:
        """Record that step finished, with what it measured."""
        self.summary["not_done"].remove(step)
        self.summary.update(fields)
        self.save_summary()


def write_atomically(path: Path, fill: Callable[[BinaryIO], object]) -> Path:
    """fill(file) on a temporary sibling of path, then renamed to path: never a half-written file."""
    partial = path.with_name(f".{path.name}.partial")
    try:
        with open(partial, "wb") as file:
            fill(file)
        os.replace(partial, path)
    except BaseException:
        with contextlib.suppress(OSError):  # a failed cleanup must not hide what failed
            partial.unlink(missing_ok=True)
        raise
    return path


def _check_room(folder: Path) -> None:
    """Refuse a folder so deep that the run's files would not fit under the system's path limit."""
    try:
        limit = os.pathconf(folder, "PC_PATH_MAX")
    except (OSError, ValueError, AttributeError):  # no pathconf (Windows): its usual limit
        limit = 4096
    length = len(os.fsencode(folder.resolve()))
    if length + ROOM > limit:
        raise QLearnError(f"out: the run folder's path has {length:,} characters, and its files need "
                          f"{ROOM} more; this system allows {limit:,}: choose a shorter --out")
    probe = folder / LONGEST_NAME
    probe.touch()  # an OSError (a name too long for this file system, say) says why
    probe.unlink()


def _link_problem(path: Path) -> str | None:
    """What is wrong with the first symbolic link on path that leads nowhere, or None."""
    for part in [path, *path.parents]:
        if not part.is_symlink():
            continue
        try:
            part.resolve(strict=True)
        except RuntimeError:  # Python before 3.13 reports a loop so
            return f"{part} is a symbolic link that loops back on itself"
        except OSError as err:
            if err.errno == errno.ELOOP:
                return f"{part} is a symbolic link that loops back on itself"
            return f"{part} is a symbolic link to {os.readlink(part)}, which does not exist"
    return None


def _json(data):
    """Strict JSON (no NaN, which other tools refuse), as bytes."""
    return (json.dumps(data, indent=2, allow_nan=False) + "\n").encode()
