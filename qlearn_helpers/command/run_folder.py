"""A run's folder: created new, every file written atomically, summary.json kept up to date."""

from __future__ import annotations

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
                    run.save_summary()
                except OSError:
                    shutil.rmtree(folder, ignore_errors=True)
                    raise
                return run
        except OSError as err:
            raise QLearnError(f"out: cannot write a run folder in {parent}: {err.strerror or err}") from None
        raise QLearnError(f"out: could not create a new run folder in {parent}")

    def write(self, name: str, write: Callable[[BinaryIO], object]) -> Path:
        """Call write(file) on a temporary file, then rename it to name; returns the path.

        An OSError names the file: "cannot write .../q_table.npy: No space left on device".
        """
        path = self.path / name
        partial = self.path / f".{name}.partial"
        with self.signals.held():
            try:
                with open(partial, "wb") as file:
                    write(file)
                os.replace(partial, path)
            except BaseException as err:
                partial.unlink(missing_ok=True)
                if isinstance(err, OSError):
                    raise OSError(err.errno, f"cannot write {path}: {err.strerror or err}") from err
                raise
        return path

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


def _json(data):
    """Strict JSON (no NaN, which other tools refuse), as bytes."""
    return (json.dumps(data, indent=2, allow_nan=False) + "\n").encode()
