"""An offline W&B run, read back with W&B's own reader, holds everything the course promises.

The reader is `wandb leet inspect --json` (wandb-core decodes the run's .wandb
transaction log; W&B 0.31 ships no Python reader). If a change in W&B empties or
renames what we log, this fails before learners sync empty runs. The run is made with
--publish, so it also holds the shared agent (issue 21): its artifact's manifest is
checked against W&B's own Artifact built from the agent folder, offline.
"""

import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import wandb

from qlearn_helpers import Config, QLearnError, make_env, train
from qlearn_helpers.command import publish
from qlearn_helpers.command.publish import load_agent, publish_agent

EPISODES, SEED = 300, 5


def inspect(run_dir, *flags):
    """W&B's reading of an offline run folder: the records (or the --summary) as JSON."""
    proc = subprocess.run([sys.executable, "-m", "wandb", "leet", "inspect", "--json", *flags, str(run_dir)],
                          capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL,
                          cwd=run_dir.parent)  # W&B's CLI leaves a debug log in ./wandb
    assert proc.returncode == 0, f"W&B could not read its own run back:\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def offline_run(tmp_path_factory):
    """A real offline run of the command line: (run folder, W&B records, W&B summary)."""
    tmp = tmp_path_factory.mktemp("wandb-run")
    out = tmp / "runs"
    proc = subprocess.run([sys.executable, "-m", "qlearn_helpers", "train", "--episodes", str(EPISODES),
                           "--seed", str(SEED), "--env-option", "is_slippery=false", "--wandb", "offline",
                           "--no-progress", "--publish", "--out", str(out)],
                          capture_output=True, text=True, timeout=300, env={**os.environ, "HOME": str(tmp)})
    assert proc.returncode == 0, proc.stderr
    [folder] = out.iterdir()
    [run_dir] = (folder / "wandb").glob("offline-run-*")
    records = [json.loads(line) for line in inspect(run_dir).splitlines() if line.strip()]
    summary = json.loads(inspect(run_dir, "--summary"))
    assert "agent saved offline (the wandb sync above uploads it) as the W&B artifact " \
           "CliffWalking-v1-q_learning" in proc.stdout
    return folder, run_dir, records, summary


def of_type(records, kind):
    return [r[kind] for r in records if r["type"] == kind]


def sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def test_the_run_finished_with_the_runs_configuration(offline_run):
    folder, _, records, summary = offline_run
    assert summary["state"] == "finished" and summary["exit_code"] == 0
    assert summary["name"] == folder.name and summary["project"] == "qlearn-course"
    config = json.loads((folder / "config.json").read_text())
    logged = summary["config"]
    assert config["env_options"] == {"is_slippery": False}  # (W&B drops an empty dict from its config)
    for name, value in config.items():
        assert logged[name] == value, name


def test_every_episode_is_a_scalar_point_with_the_values_training_produced(offline_run):
    _, _, records, _ = offline_run
    rows = [h["item"] for h in of_type(records, "history") if "train/episode_return" in h["item"]]
    assert [row["episode"] for row in rows] == list(range(1, EPISODES + 1))
    # The same seed trains the same agent again: an independent run of train() is the reference.
    env = make_env("CliffWalking-v1", is_slippery=False)
    reference = train(env, Config.quick(n_training_episodes=EPISODES, seed=SEED), progress=False)
    env.close()
    assert [row["train/episode_return"] for row in rows] == reference.episode_returns.tolist()
    assert [row["train/episode_length"] for row in rows] == reference.episode_lengths.tolist()
    np.testing.assert_allclose([row["train/epsilon"] for row in rows], reference.epsilons, rtol=1e-12)
    metrics = of_type(records, "metric")
    assert {"glob_name": "train/*", "step_metric": "episode"}.items() <= \
        {k: v for m in metrics for k, v in m.items()}.items()


def test_the_three_plots_and_the_gif_are_the_run_folders_files(offline_run):
    folder, run_dir, _, summary = offline_run
    media = summary["summary"]
    for stem in ("episode_reward", "episode_length", "training_error"):
        image = media[f"plots/{stem}"]
        assert image["_type"] == "image-file" and image["format"] == "png"
        assert image["sha256"] == sha256(run_dir / "files" / image["path"]) == sha256(folder / f"{stem}.png")
    video = media["greedy_path"]
    assert video["_type"] == "video-file" and video["path"].endswith(".gif")
    assert video["sha256"] == sha256(run_dir / "files" / video["path"]) == sha256(folder / "greedy_path.gif")


def artifacts(records, kind):
    return [a for a in of_type(records, "artifact") if a["type"] == kind]


def test_the_q_table_is_logged_cell_for_cell(offline_run):
    folder, run_dir, records, summary = offline_run
    table = summary["summary"]["q_table"]
    assert table["_type"] == "table-file" and (table["nrows"], table["ncols"]) == (48, 5)
    assert (summary["summary"]["q_table/rows"], summary["summary"]["q_table/rows_shown"]) == (48, 48)
    logged = json.loads((run_dir / "files" / table["path"]).read_text())
    assert logged["columns"] == ["state", "action_0", "action_1", "action_2", "action_3"]
    rows = np.array(logged["data"], dtype=float)
    np.testing.assert_array_equal(rows[:, 0], np.arange(48))
    np.testing.assert_array_equal(rows[:, 1:], np.load(folder / "q_table.npy"))
    # `wandb sync` uploads each artifact from its staged copy: it must be in the run folder.
    for artifact in of_type(records, "artifact"):
        for entry in artifact["manifest"]["contents"]:
            assert Path(entry["local_path"]).is_relative_to(folder) and Path(entry["local_path"]).is_file()


def test_the_whole_q_table_is_an_artifact_file(offline_run):
    folder, _, records, _ = offline_run
    [artifact] = artifacts(records, "q-table")
    [entry] = artifact["manifest"]["contents"]
    assert entry["path"] == "q_table.npy" and json.loads(artifact["metadata"]) == {"shape": [48, 4],
                                                                                 "dtype": "float64"}
    assert Path(entry["local_path"]).read_bytes() == (folder / "q_table.npy").read_bytes()


def w_and_b_artifact(folder, name):
    """W&B's own Artifact of the files in folder, built offline: its manifest digest is what it uploads."""
    artifact = wandb.Artifact(name, type="model")
    for path in sorted(folder.iterdir()):
        artifact.add_file(str(path), name=path.name)
    return artifact


def test_the_published_agent_is_a_model_artifact_with_its_card(offline_run):
    folder, _, records, _ = offline_run
    [logged] = artifacts(records, "model")
    agent = folder / "agent"
    card = json.loads((agent / "model_card.json").read_text())
    assert logged["name"] == "CliffWalking-v1-q_learning" and logged["aliases"] == ["latest"]
    assert json.loads(logged["metadata"]) == card
    assert sorted(e["path"] for e in logged["manifest"]["contents"]) == [
        "README.md", "greedy_path.gif", "model_card.json", "q_table.npy"]
    assert w_and_b_artifact(agent, logged["name"]).manifest.digest() == logged["digest"]
    for entry in logged["manifest"]["contents"]:  # the staged copies are the agent's files
        assert Path(entry["local_path"]).read_bytes() == (agent / entry["path"]).read_bytes()
    # The card: world, algorithm, settings, seed, evaluation with its interval, exact returns, table.
    assert card["world"] == {"env_id": "CliffWalking-v1", "options": {"is_slippery": False}}
    assert card["algorithm"] == "q_learning" and card["seed"] == SEED == card["settings"]["seed"]
    assert card["evaluation"] == {"episodes": 100, "seeds": "0..99", "max_steps": 99, "mean": -13.0,
                                  "std": 0.0, "ci95": [-13.0, -13.0]}
    assert card["exact"] == {"greedy_return": -13.0, "best_return": -13.0, "max_steps": 99}
    assert card["table"]["sha256"] == publish.sha256(np.load(agent / "q_table.npy"))
    assert (agent / "greedy_path.gif").read_bytes() == (folder / "greedy_path.gif").read_bytes()
    assert "95 % interval of the mean [-13, -13]" in (agent / "README.md").read_text()


@pytest.mark.parametrize("where", ["run folder", "agent folder", "offline run"])
def test_the_agent_loads_back_and_plays_the_same(offline_run, where):
    folder, run_dir, _, _ = offline_run
    source = {"run folder": folder, "agent folder": folder / "agent", "offline run": run_dir}[where]
    agent = load_agent(source)
    np.testing.assert_array_equal(agent.Qtable, np.load(folder / "q_table.npy"))
    assert agent.same_evaluation and agent.evaluation["mean"] == -13.0 and agent.exact["greedy_return"] == -13


def test_a_changed_table_is_refused_on_load(offline_run, tmp_path):
    folder = offline_run[0]
    copy = tmp_path / "agent"
    copy.mkdir()
    for path in (folder / "agent").iterdir():
        (copy / path.name).write_bytes(path.read_bytes())
    Q = np.load(copy / "q_table.npy")
    Q[36, 0] += 1e-9
    np.save(copy / "q_table.npy", Q)
    with pytest.raises(QLearnError, match="is not the table its card describes"):
        load_agent(copy)


def test_publish_agent_in_one_call_offline_and_back(tmp_path):
    env = make_env("FrozenLake-v1", is_slippery=True)
    config = Config.quick(env_id="FrozenLake-v1", n_training_episodes=2_000, max_steps=100,
                          eval_seed=tuple(range(10, 60)), n_eval_episodes=50)
    result = train(env, config, progress=False)
    shared = publish_agent(result.Qtable, config, env_options={"is_slippery": True}, mode="offline",
                           directory=tmp_path / "agents", episodes_trained=2_000)
    [run_dir] = (shared.folder.parent / "wandb").glob("offline-run-*")
    assert shared.sync == f"wandb sync {run_dir}" and shared.artifact == "FrozenLake-v1-q_learning"
    [logged] = [json.loads(line)["artifact"] for line in inspect(run_dir).splitlines()
                if json.loads(line)["type"] == "artifact"]
    assert json.loads(logged["metadata"]) == shared.card
    assert w_and_b_artifact(shared.folder, logged["name"]).manifest.digest() == logged["digest"]
    card = shared.card
    assert card["evaluation"]["seeds"] == "10..59" and card["evaluation"]["episodes"] == 50
    low, high = card["evaluation"]["ci95"]
    assert low < card["evaluation"]["mean"] < high  # a slippery lake: the episodes differ
    assert card["exact"]["best_return"] >= card["exact"]["greedy_return"] > 0
    agent = load_agent(shared.folder.parent)
    assert agent.same_evaluation and np.array_equal(agent.Qtable, result.Qtable)


def test_the_evaluation_is_in_the_run_summary(offline_run):
    folder, _, _, summary = offline_run
    written = json.loads((folder / "summary.json").read_text())
    logged = summary["summary"]
    assert (logged["eval/mean_reward"], logged["eval/std_reward"]) == (written["mean_reward"],
                                                                       written["std_reward"]) == (-13, 0)
    assert logged["train/episodes"] == EPISODES and logged["train/interrupted"] is False


def test_load_agent_refuses_what_is_not_an_agent_in_one_error(tmp_path):
    with pytest.raises(QLearnError, match="source must be an agent folder"):
        load_agent(tmp_path)
    with pytest.raises(QLearnError, match="source must be an agent folder"):
        load_agent("not an artifact name")
    # An artifact name while W&B's server is a closed local port: one error, quickly.
    started = time.perf_counter()
    with pytest.raises(QLearnError, match="cannot download the artifact me/qlearn-course/x:latest from W&B"):
        load_agent("me/qlearn-course/x:latest", download_to=tmp_path)
    assert time.perf_counter() - started < 60
