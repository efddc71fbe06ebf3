import numpy as np
import pytest

from qlearn_helpers import QLearnError
from qlearn_helpers.tracking import log_training, resolve_mode, sync_command
from qlearn_helpers.training import TrainingResult


@pytest.fixture
def no_credentials(monkeypatch, tmp_path):
    monkeypatch.setenv("HOME", str(tmp_path))  # no ~/.netrc
    monkeypatch.delenv("WANDB_API_KEY", raising=False)
    monkeypatch.delenv("WANDB_MODE", raising=False)
    monkeypatch.delenv("NETRC", raising=False)
    monkeypatch.delenv("WANDB_BASE_URL", raising=False)


def test_auto_is_offline_without_credentials(no_credentials):
    assert resolve_mode("auto") == "offline"


def test_auto_is_online_with_a_key_and_a_users_wandb_mode_wins(no_credentials, monkeypatch):
    monkeypatch.setenv("WANDB_API_KEY", "x" * 40)
    assert resolve_mode("auto") == "online"
    monkeypatch.setenv("WANDB_MODE", "disabled")
    assert resolve_mode("auto") == "disabled"


def test_netrc_counts_as_credentials(no_credentials, tmp_path):
    (tmp_path / ".netrc").write_text("machine api.wandb.ai\n  login user\n  password abc\n")
    (tmp_path / ".netrc").chmod(0o600)
    assert resolve_mode("auto") == "online"


def test_online_without_a_key_is_refused_instead_of_prompting(no_credentials):
    with pytest.raises(QLearnError, match="wandb login"):
        resolve_mode("online")


def test_unknown_mode_is_refused():
    with pytest.raises(QLearnError, match="auto, online, offline, disabled"):
        resolve_mode("cloud")


class RecordingRun:
    """Stands in for a wandb Run: keeps what is logged."""

    def __init__(self):
        self.rows, self.summary, self.metrics = [], {}, []

    def define_metric(self, name, **kwargs):
        self.metrics.append(name)

    def log(self, row):
        self.rows.append(row)


def result_with(n):
    returns = -np.arange(n, dtype=float)
    return TrainingResult(np.zeros((2, 2)), returns, np.arange(n), np.zeros(3), np.linspace(1, 0, n))


def test_short_runs_log_every_episode():
    run = RecordingRun()
    log_training(run, result_with(300))
    assert len(run.rows) == 300
    assert run.rows[9] == {"episode": 10, "train/episode_return": -9.0, "train/episode_length": 9.0,
                           "train/epsilon": pytest.approx(1 - 9 / 299)}
    assert run.summary["train/episodes_per_point"] == 1


def test_long_runs_log_block_means_at_most_max_points():
    run = RecordingRun()
    log_training(run, result_with(100_000))
    assert len(run.rows) == 5_000 and run.summary["train/episodes_per_point"] == 20
    assert run.rows[0]["train/episode_return"] == pytest.approx(-9.5)  # mean of 0..-19
    assert run.rows[-1]["episode"] == 100_000


def test_offline_run_gets_a_sync_command(tmp_path):
    from qlearn_helpers import Config
    from qlearn_helpers.tracking import start_run

    run = start_run(Config(), "offline", directory=str(tmp_path))
    try:
        assert sync_command(run).startswith(f"wandb sync {tmp_path}")
    finally:
        run.finish()
    disabled = start_run(Config(), "disabled")
    assert sync_command(disabled) is None
    disabled.finish()
