"""The W&B Sweeps config drives the course's own CLI: every parameter is a flag, every value valid."""

import itertools
from pathlib import Path

import yaml

from qlearn_helpers.cli import build_parser, config_from_args

SWEEP = Path(__file__).resolve().parents[1] / "sweeps" / "cliffwalking.yaml"


def test_sweep_config_runs_the_train_command_with_every_combination():
    sweep = yaml.safe_load(SWEEP.read_text())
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
