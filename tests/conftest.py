"""Test-wide safety: W&B stays offline and any stray request to its servers fails at once."""

import os

import pytest

os.environ["WANDB_MODE"] = "offline"
os.environ["WANDB_SILENT"] = "true"
os.environ["WANDB_BASE_URL"] = "http://127.0.0.1:9"  # nothing listens on the discard port
os.environ.pop("WANDB_API_KEY", None)
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


@pytest.fixture
def cliff():
    from qlearn_helpers import make_env

    env = make_env("CliffWalking-v1")
    yield env
    env.close()
