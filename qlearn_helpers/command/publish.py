"""Share a trained agent: its Q-table as a W&B artifact with a model card, and one call that loads it back.

In a notebook::

    from qlearn_helpers.command.publish import load_agent, publish_agent
    shared = publish_agent(result.Qtable, config)   # offline without a key: shared.sync uploads it
    agent = load_agent(shared.folder)               # or load_agent("entity/qlearn-course/<name>:latest")

On the command line: ``python -m qlearn_helpers train --publish``. The agent's folder holds
q_table.npy, model_card.json (what README.md says, as data), README.md and the replay GIF; the
artifact is that folder. The card's evaluation is on fixed seeds, so loading the agent plays the
very same episodes again, and says whether it is the same table and the same score.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO

import numpy as np

from ..config import Config
from ..errors import QLearnError, check_q_table
from ..evaluation import evaluate_agent
from ..timeouts import within
from .run_folder import write_atomically
from .world import open_env

if TYPE_CHECKING:
    from wandb.sdk.wandb_run import Run

CARD_FORMAT = "qlearn-course agent 1"
"""What model_card.json's "format" says; load_agent refuses other formats."""
ARTIFACT_TYPE = "model"
FILES = ("q_table.npy", "model_card.json", "README.md")
"""The files of every agent folder (greedy_path.gif too, when the world can draw itself)."""
MAX_EXACT_WORK = 10**9
"""Most (states x actions x outcomes x steps) the exact returns may cost; larger worlds skip them."""
DOWNLOAD_SECONDS = 120.0
"""Longest wait for W&B to find and download an online agent."""


@dataclass(frozen=True)
class Published:
    """Where a published agent is: its folder, its card, the artifact's name and the upload command."""

    folder: Path
    card: dict[str, Any]
    artifact: str
    sync: str | None
    """The `wandb sync ...` command that uploads it (None when the run was online)."""


@dataclass(frozen=True)
class LoadedAgent:
    """An agent loaded back and played again on its card's seeds."""

    Qtable: np.ndarray
    card: dict[str, Any]
    evaluation: dict[str, Any]
    """The new evaluation, on the card's seeds (mean, std, ci95, episodes, seeds)."""
    exact: dict[str, Any]
    """greedy_return and best_return computed again (None where the world has no model)."""
    folder: Path

    @property
    def same_evaluation(self) -> bool:
        """True when playing the card's seeds again gives the card's mean and exact return."""
        return (self.evaluation["mean"] == self.card["evaluation"]["mean"]
                and self.exact["greedy_return"] == self.card["exact"]["greedy_return"])


def sha256(Qtable: np.ndarray) -> str:
    """The table's fingerprint: SHA-256 of its shape, dtype and bytes (the same table, the same text)."""
    digest = hashlib.sha256(f"{Qtable.shape}{Qtable.dtype.str}".encode())
    digest.update(np.ascontiguousarray(Qtable).tobytes())
    return digest.hexdigest()


def _seeds_text(seeds: Sequence[int]) -> str | list[int]:
    """Seeds as 'a..b' when they count up by one (a card stays small), else the list."""
    seeds = list(seeds)
    if len(seeds) > 1 and seeds == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"{seeds[0]}..{seeds[-1]}"
    return seeds


def _seeds_from(text: str | list[int]) -> list[int]:
    if isinstance(text, str):
        first, _, last = text.partition("..")
        return list(range(int(first), int(last) + 1))
    return [int(s) for s in text]


def evaluate_on_seeds(env: Any, Qtable: np.ndarray, max_steps: int, seeds: Sequence[int]) -> dict[str, Any]:
    """The greedy policy's return on each seed: mean, std, and a 95 % interval of the mean (Student's t)."""
    from ..course.experiments import student_t_95

    returns = np.array([evaluate_agent(env, max_steps, 1, Qtable, [seed])[0] for seed in seeds])
    n, mean = len(returns), float(returns.mean())
    half = student_t_95(n - 1) * float(returns.std(ddof=1)) / math.sqrt(n) if n > 1 else 0.0
    return {"episodes": n, "seeds": _seeds_text(seeds), "max_steps": max_steps, "mean": mean,
            "std": float(returns.std()), "ci95": [mean - half, mean + half]}


def exact_returns(env: Any, Qtable: np.ndarray, max_steps: int) -> dict[str, Any]:
    """greedy_return beside best_return within max_steps, from the world's model; None without one."""
    from ..course.oracle import best_return, greedy_return
    from ..transitions import transition_table

    try:
        transitions = transition_table(env)
    except QLearnError as err:
        return {"greedy_return": None, "best_return": None, "max_steps": max_steps, "why": str(err)}
    work = transitions.prob.size * max_steps
    if work > MAX_EXACT_WORK:
        return {"greedy_return": None, "best_return": None, "max_steps": max_steps,
                "why": f"too large to compute here ({work:,} > {MAX_EXACT_WORK:,} cell-steps)"}
    return {"greedy_return": greedy_return(env, Qtable, max_steps),
            "best_return": best_return(env, max_steps), "max_steps": max_steps}


def agent_card(Qtable: np.ndarray, config: Config, *, algorithm: str = "q_learning",
               env_options: Mapping[str, object] | None = None, episodes_trained: int | None = None,
               replay: str | None = "greedy_path.gif") -> dict[str, Any]:
    """The model card as data: world, algorithm, settings, seed, evaluation, exact returns, table."""
    import gymnasium

    options = dict(env_options or {})
    env = open_env(config.env_id, options)
    try:
        check_q_table(Qtable, env)
        seeds = list(config.eval_seed) or list(range(config.n_eval_episodes))
        evaluation = evaluate_on_seeds(env, Qtable, config.max_steps, seeds)
        exact = exact_returns(env, Qtable, config.max_steps)
    finally:
        env.close()
    return {
        "format": CARD_FORMAT,
        "world": {"env_id": config.env_id, "options": json.loads(json.dumps(options))},
        "algorithm": algorithm, "seed": config.seed,
        "settings": {**config.to_dict(),
                     "eval_seed": _seeds_text(config.eval_seed) if config.eval_seed else []},
        "episodes_trained": episodes_trained,
        "evaluation": evaluation, "exact": exact,
        "table": {"file": "q_table.npy", "shape": list(Qtable.shape), "dtype": str(Qtable.dtype),
                  "sha256": sha256(Qtable)},
        "replay": replay,
        "made_with": {"gymnasium": gymnasium.__version__, "numpy": np.__version__},
    }


def card_text(card: Mapping[str, Any]) -> str:
    """The model card as Markdown (README.md of the artifact)."""
    world, ev, exact = card["world"], card["evaluation"], card["exact"]
    options = ", ".join(f"{k}={v}" for k, v in world["options"].items()) or "none"
    settings = ", ".join(f"{k}={v}" for k, v in card["settings"].items() if k != "eval_seed")
    if exact["greedy_return"] is None:
        exact_line = f"- Exact returns: not computed ({exact['why']})"
    else:
        exact_line = (f"- Exact expected return of the greedy policy within {exact['max_steps']} steps: "
                      f"{exact['greedy_return']:.6g}; the best any policy can expect: "
                      f"{exact['best_return']:.6g} (value iteration over the world's model)")
    lines = [
        f"# {card['algorithm']} on {world['env_id']}",
        "",
        "A tabular agent trained with qlearn-course. Load it with "
        "`qlearn_helpers.command.publish.load_agent(<this folder or artifact>)`.",
        "",
        f"- World: `{world['env_id']}`, options: {options}",
        f"- Algorithm: `{card['algorithm']}`, seed {card['seed']}"
        + (f", {card['episodes_trained']:,} episodes trained" if card["episodes_trained"] else ""),
        f"- Settings: {settings}",
        f"- Greedy evaluation on the fixed seeds {ev['seeds']} ({ev['episodes']} episodes, at most "
        f"{ev['max_steps']} steps each): mean {ev['mean']:.6g}, std {ev['std']:.6g}, 95 % interval "
        f"of the mean [{ev['ci95'][0]:.6g}, {ev['ci95'][1]:.6g}] (Student's t)",
        exact_line,
        f"- Q-table: `q_table.npy`, {card['table']['shape'][0]} states x {card['table']['shape'][1]} "
        f"actions, SHA-256 {card['table']['sha256']}",
        f"- Replay: `{card['replay']}`" if card["replay"]
        else "- Replay: none (the world cannot draw itself)",
    ]
    return "\n".join(lines) + "\n"


def write_agent(folder: Path, Qtable: np.ndarray, card: Mapping[str, Any],
                gif: str | os.PathLike[str] | None = None,
                write: Callable[[str, Callable[[BinaryIO], object]], Path] | None = None) -> Path:
    """Write the agent folder: q_table.npy, model_card.json, README.md and the GIF; returns the folder.

    write(name, fill) writes one file of the folder (the command passes its run folder's
    atomic, signal-safe writer); by default each file goes under a temporary name, then renamed.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    write = write or (lambda name, fill: write_atomically(folder / name, fill))
    write("q_table.npy", lambda f: np.save(f, Qtable))
    write("model_card.json", lambda f: f.write((json.dumps(card, indent=2, allow_nan=False) + "\n").encode()))
    write("README.md", lambda f: f.write(card_text(card).encode()))
    if gif is not None and card.get("replay"):
        write(card["replay"], lambda f: f.write(Path(gif).read_bytes()))
    return folder


def artifact_name(card: Mapping[str, Any]) -> str:
    """The artifact's name: world and algorithm, in the letters W&B allows."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", f"{card['world']['env_id']}-{card['algorithm']}")


def log_agent(run: Run, folder: Path, card: Mapping[str, Any]) -> str:
    """Log the agent folder to run as a `model` artifact whose metadata is the card; returns its name."""
    import wandb

    name = artifact_name(card)
    ev = card["evaluation"]
    artifact = wandb.Artifact(name, type=ARTIFACT_TYPE, metadata=dict(card),
                              description=f"{card['algorithm']} on {card['world']['env_id']}: greedy mean "
                                          f"{ev['mean']:.6g} on seeds {ev['seeds']}")
    for path in sorted(Path(folder).iterdir()):
        if path.is_file() and not path.name.startswith("."):
            artifact.add_file(str(path), name=path.name)
    run.log_artifact(artifact, aliases=["latest"])
    return name


def _replay(folder: Path, Qtable: np.ndarray, config: Config, options: Mapping[str, object]) -> Path | None:
    """Record the greedy path as a GIF in folder; None when the world cannot draw itself."""
    from ..recording import greedy_frames, save_gif

    try:
        env = open_env(config.env_id, options, render_mode="rgb_array")
    except QLearnError:
        return None
    try:
        seed = config.eval_seed[0] if config.eval_seed else 0
        recording = greedy_frames(env, Qtable, config.max_steps, seed=seed, max_frames=100)
        fps = env.metadata.get("render_fps") or 4
    finally:
        env.close()
    return Path(save_gif(recording.frames, folder / "greedy_path.gif", fps=fps))


def publish_agent(Qtable: np.ndarray, config: Config, *, algorithm: str = "q_learning",
                  env_options: Mapping[str, object] | None = None,
                  directory: str | os.PathLike[str] = "agents",
                  mode: str = "auto", gif: str | os.PathLike[str] | None = None,
                  episodes_trained: int | None = None, project: str = "qlearn-course") -> Published:
    """Publish a trained table: its card, its folder, and a W&B run that logs it as a `model` artifact.

    Args:
        Qtable: the trained table (states x actions).
        config: what it was trained with; its env_id, seed, max_steps and evaluation seeds
            (eval_seed, else 0..n_eval_episodes-1) go on the card.
        algorithm, env_options: how it was trained, and the world's options.
        directory: where the agent's folder `<time>-<world>-<algorithm>/` is made; it holds
            agent/ (what the artifact holds) and wandb/ (the W&B run).
        mode: W&B's mode, as tracking.start_run takes it: offline until you sync without a key.
        gif: a replay GIF to include (default: one is recorded when the world can draw itself).
        episodes_trained: how many episodes trained it, for the card.

    Returns:
        A Published: folder (the agent folder), card, artifact name, and the sync command.
    """
    from . import tracking

    if mode == "disabled":
        raise QLearnError("mode must be auto, online or offline to publish: disabled logs nothing")
    options = dict(env_options or {})
    card = agent_card(Qtable, config, algorithm=algorithm, env_options=options,  # checks everything first
                      episodes_trained=episodes_trained)
    stem = f"{datetime.now():%Y%m%d-%H%M%S}-{config.env_id.replace('/', '_')}-{algorithm}"
    home = Path(directory) / stem
    for i in range(2, 1000):
        if not home.exists():
            break
        home = Path(directory) / f"{stem}-{i}"
    folder = home / "agent"
    folder.mkdir(parents=True)
    if gif is not None:
        shutil.copyfile(gif, folder / "greedy_path.gif")
    elif _replay(folder, Qtable, config, options) is None:
        card["replay"] = None
    write_agent(folder, Qtable, card)
    run = tracking.start_run({"agent": card}, mode, project=project, directory=home, name=stem,
                             job_type="publish")
    try:
        name = log_agent(run, folder, card)
        sync = tracking.sync_command(run)
    finally:
        run.finish()
    return Published(folder, card, name, sync)


def find_agent_folder(source: str | os.PathLike[str]) -> Path | None:
    """The agent folder that source names: itself, a run folder's agent/, or an offline run's."""
    path = Path(source)
    for folder in (path, path / "agent", path.parent.parent / "agent"):
        if (folder / "model_card.json").is_file():
            return folder
    return None


def _download(name: str, root: Path) -> Path:
    """Download an online artifact (entity/project/name:alias) into root, within DOWNLOAD_SECONDS."""
    import wandb

    def fetch():
        return Path(wandb.Api(timeout=30).artifact(name, type=ARTIFACT_TYPE).download(root=str(root)))

    try:
        return within(DOWNLOAD_SECONDS, fetch)
    except TimeoutError:
        raise QLearnError(f"W&B did not deliver the artifact {name} within {DOWNLOAD_SECONDS:g} s") from None
    except Exception as err:  # wandb's CommError, a missing key, an unknown name, ...
        raise QLearnError(f"cannot download the artifact {name} from W&B: "
                          f"{type(err).__name__}: {err}") from None


def load_agent(source: str | os.PathLike[str], *,
               download_to: str | os.PathLike[str] = "agents") -> LoadedAgent:
    """Load a published agent and play its card's seeds again; QLearnError if the table is not the card's.

    source: an agent folder, a run folder holding agent/ (the command's --publish, or
    publish_agent's), its offline W&B run folder, or an online artifact's name such as
    "entity/qlearn-course/CliffWalking-v1-q_learning:latest" (downloaded into download_to).
    """
    folder = find_agent_folder(source)
    if folder is None:
        text = str(source)
        if Path(text).exists() or not re.fullmatch(r"[\w.-]+(/[\w.-]+){1,2}:[\w.-]+", text):
            raise QLearnError(f"source must be an agent folder (with model_card.json), a run folder "
                              f"holding agent/, or an artifact name entity/project/name:alias; got {text!r}")
        target = Path(download_to) / re.sub(r"[^A-Za-z0-9_.-]", "_", text)
        folder = _download(text, target)
    try:
        card = json.loads((folder / "model_card.json").read_text(encoding="utf-8"))
        Qtable = np.load(folder / "q_table.npy", allow_pickle=False)
    except (OSError, ValueError) as err:
        raise QLearnError(f"cannot read the agent in {folder}: {err}") from None
    if not isinstance(card, dict) or card.get("format") != CARD_FORMAT:
        raise QLearnError(f"{folder / 'model_card.json'} is not a card of this course ({CARD_FORMAT!r})")
    if sha256(Qtable) != card["table"]["sha256"]:
        raise QLearnError(f"{folder / 'q_table.npy'} is not the table its card describes (its SHA-256 "
                          f"differs): the file was changed or replaced")
    env = open_env(card["world"]["env_id"], card["world"]["options"])
    try:
        started = time.perf_counter()
        evaluation = evaluate_on_seeds(env, Qtable, card["evaluation"]["max_steps"],
                                       _seeds_from(card["evaluation"]["seeds"]))
        evaluation["seconds"] = round(time.perf_counter() - started, 3)
        exact = exact_returns(env, Qtable, card["exact"]["max_steps"])
    finally:
        env.close()
    return LoadedAgent(Qtable, card, evaluation, exact, folder)
