"""The W&B Sweeps config ships in the package, drives the course's own CLI (every parameter a
flag, every value valid), and is written out the same wherever the package is installed."""

import itertools
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from qlearn_helpers import QLearnError
from qlearn_helpers.command.cli import build_parser, config_from_args
from qlearn_helpers.command.sweeps import sweep_config, sweep_names, write_sweep_config

ROOT = Path(__file__).resolve().parents[1]


def test_sweep_config_runs_the_train_command_with_every_combination():
    sweep = yaml.safe_load(sweep_config())
    assert sweep["method"] in {"grid", "random", "bayes"}
    assert sweep["metric"] == {"name": "eval/mean_reward", "goal": "maximize"}  # what log_results writes
    command = sweep["command"]
    assert command[:5] == ["${env}", "${interpreter}", "-m", "qlearn_helpers", "train"]
    assert command[-1] == "${args}"
    params = sweep["parameters"]
    names = list(params)
    choices = [p["values"] if "values" in p else [p["value"]] for p in params.values()]
    parser = build_parser()
    for combo in itertools.product(*choices):
        for style in ("{n}={v}", "{n} {v}"):  # wandb has rendered ${args} both ways
            args = " ".join("--" + style.format(n=n, v=v) for n, v in zip(names, combo)).split()
            config = config_from_args(parser.parse_args(command[4:-1] + args))
            assert config.max_epsilon == combo[names.index("max-epsilon")]
            assert config.decay_rate == 0.0 and config.min_epsilon <= config.max_epsilon


def test_the_clone_keeps_the_same_text_as_the_package():
    for name in sweep_names():
        assert (ROOT / "sweeps" / f"{name}.yaml").read_text() == sweep_config(name), (
            "run `python -m qlearn_helpers sweep sweeps --force`")
    assert sorted(p.stem for p in (ROOT / "sweeps").glob("*.yaml")) == sweep_names()


def test_write_sweep_config_to_a_folder_or_a_file(tmp_path):
    written = write_sweep_config(tmp_path)
    assert written == tmp_path / "cliffwalking.yaml" and written.read_text() == sweep_config()
    other = write_sweep_config(tmp_path / "mine.yaml")
    assert other.read_text() == sweep_config()


def test_an_unknown_sweep_is_refused_by_name():
    with pytest.raises(QLearnError, match=r"name must be one of cliffwalking, got 'cliff'"):
        sweep_config("cliff")


def test_the_module_writes_it_from_a_terminal(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "qlearn_helpers", "sweep", str(tmp_path)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "cliffwalking.yaml").read_text() == sweep_config()
    assert f"wandb sweep {tmp_path / 'cliffwalking.yaml'}" in proc.stdout


def test_a_path_ending_in_a_slash_is_a_folder_that_must_exist(tmp_path):
    with pytest.raises(QLearnError, match="is not a folder: create it first"):
        write_sweep_config(f"{tmp_path / 'missing'}/")
    assert list(tmp_path.iterdir()) == []
    assert write_sweep_config(f"{tmp_path}/") == tmp_path / "cliffwalking.yaml"


def test_a_failed_write_leaves_no_file_behind(tmp_path):
    """The sweep command writes through write_atomically (a real full disk: tests/test_faults.py)."""
    from qlearn_helpers.command.run_folder import write_atomically

    def half_then_full(file):  # the first bytes go in, then the disk is full
        file.write(b"method: ")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left on device"):
        write_atomically(tmp_path / "cliffwalking.yaml", half_then_full)
    assert list(tmp_path.iterdir()) == []


def test_the_printed_command_is_quoted_for_a_shell(tmp_path):
    folder = tmp_path / "my sweeps $(x)"
    folder.mkdir()
    proc = subprocess.run([sys.executable, "-m", "qlearn_helpers", "sweep", str(folder)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().endswith(f"wandb sweep '{folder / 'cliffwalking.yaml'}'")
