"""The `train` command: flags -> checks -> train -> evaluate -> a run folder (and a W&B run).

Everything that can be checked is checked before training starts, and a bad value
stops the command with one line on stderr. After training nothing may cost the
learner the run: each file is written as soon as it exists, under a temporary name
that is then renamed, and summary.json always says what was and was not done.

Exit status:
  0    the run folder is complete. Ctrl-C (or SIGTERM, SIGHUP) during training only ends the
       training early; summary.json then says "interrupted": "training". A stdout or
       stderr that cannot be written (a closed pipe, a full disk) only loses the messages.
  1    something failed once training had started: the world raised (the finished episodes are
       kept: q_table.npy, the plots, summary.json naming the error and its episode), or a file
       could not be written (disk full, say; the message names it). summary.json (if it can
       still be written) says what was done.
  2    a bad value, refused before training: nothing is written.
  130  Ctrl-C after training (143 for SIGTERM, 129 for SIGHUP): the folder keeps everything
       finished until then; summary.json names the step interrupted and lists the steps not done.
"""

from __future__ import annotations

import argparse
import atexit
import dataclasses
import os
import shlex
import shutil
import signal
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ..algorithms import ALGORITHMS
from ..config import FIELD_DOCS, MAX_EPISODES, MAX_EVAL_EPISODES, Config, check_eval_budget
from ..errors import QLearnError, check_range
from ..evaluation import evaluate_agent
from ..recording import greedy_frames, save_gif
from ..training import TrainingResult, train
from ..worlds import seeded_options
from . import sweeps, tracking
from .run_folder import STEPS, RunFolder
from .signals import Signals, UnfailingStream
from .world import GuardedWorld, env_options, one_line, open_env, option_value, seeded_map_note

__all__ = ["build_parser", "config_from_args", "env_options", "main", "open_env", "option_value"]

FLAG_NAMES = {
    "env_id": ("--env", "--env-id"),
    "n_training_episodes": ("--episodes", "--n-training-episodes"),
    "n_eval_episodes": ("--eval-episodes", "--n-eval-episodes"),
}
"""The article-friendly flags of a few fields; every other field's flag is its name with dashes."""
PRESETS = {"quick": Config.quick, "article": Config}
MAX_GIF_FRAMES = 100
"""Most frames of the run's GIF (the greedy path, one frame a step)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        """One line on stderr and exit status 2: no usage dump, no traceback."""
        self.exit(2, f"{self.prog}: error: {message}\n")


def _flag_bool(text):
    value = option_value(text)
    if not isinstance(value, bool):
        raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")
    return value


def _seeds(text):
    """One seed ('7') or an inclusive range of them ('0..99') for --eval-seed."""
    first, dots, last = text.partition("..")
    try:
        low, high = int(first), int(last if dots else first)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a seed or a range such as 0..99, got {text!r}") from None
    if high < low:
        raise argparse.ArgumentTypeError(f"a range must go up, such as 0..99; {text!r} is empty")
    if high - low >= MAX_EVAL_EPISODES:
        raise argparse.ArgumentTypeError(f"a range holds at most {MAX_EVAL_EPISODES:,} seeds, got {text!r}")
    return range(low, high + 1)


def _flag_type(default):
    """(argparse type, metavar) for a Config field, from its default value."""
    if isinstance(default, bool):
        return _flag_bool, "BOOL"
    if isinstance(default, tuple):
        return _seeds, "SEED"
    return type(default), {int: "N", float: "X", str: "ID"}[type(default)]


def _shown(value):
    if isinstance(value, tuple):
        return " ".join(map(str, value)) or "none"
    return str(value)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of `python -m qlearn_helpers`: one flag per Config field, and the run's own."""
    parser = _Parser(prog="qlearn", description="Tabular Q-learning on Gymnasium toy-text worlds.")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    quick, article = Config.quick(), Config()
    cmd = commands.add_parser(
        "train", allow_abbrev=False, help="train, evaluate and write a run folder",
        description=(
            f"Train on an environment, evaluate the greedy policy, write plots, GIF, Q-table and "
            f"JSON to a new run folder, and log a W&B run. The default preset 'quick' is the "
            f"article's hyperparameters with {quick.n_training_episodes:,} episodes instead of "
            f"{article.n_training_episodes:,}: with its other values the greedy policy reaches "
            f"the best mean reward, -13, after a few hundred. --preset article runs all of them. "
            f"Exit status: 0 done (Ctrl-C during training only ends it early), 1 a failure once "
            f"training started (the world raised, a disk filled; the folder keeps what was "
            f"finished), 2 a bad value (nothing written), 130/143 Ctrl-C/SIGTERM after training "
            f"(the folder keeps what was finished)."))
    cmd.add_argument("--preset", choices=PRESETS, default="quick",
                     help="starting values; the flags below override them (default: quick)")
    for field in dataclasses.fields(Config):
        default = getattr(quick, field.name)
        kind, metavar = _flag_type(default)
        later = getattr(article, field.name)
        also = f"; --preset article: {_shown(later)}" if later != default else ""
        doc = FIELD_DOCS[field.name]
        if field.name == "eval_seed":
            doc += " 0..99 stands for 0, 1, ..., 99."
        cmd.add_argument(*FLAG_NAMES.get(field.name, ("--" + field.name.replace("_", "-"),)),
                         dest=field.name, type=kind, metavar=metavar, default=None,
                         nargs="+" if isinstance(default, tuple) else None,
                         help=f"{doc} (default: {_shown(default)}{also})".replace("%", "%%"))
    cmd.add_argument("--env-option", action="append", default=[], metavar="KEY=VALUE",
                     help="an option of the environment, e.g. is_slippery=true (true/false, none, "
                          "numbers, text, and tuples such as reward_schedule=1,0,0 or bins=6,6,8,8 "
                          "are understood; repeat for more, each key once)")
    cmd.add_argument("--algorithm", choices=list(ALGORITHMS), default="q_learning",
                     help="the update rule (default: q_learning)")
    cmd.add_argument("--out", type=Path, default=Path("runs"),
                     help="each run gets a new folder inside this one (default: runs)")
    cmd.add_argument("--wandb", choices=tracking.MODES, default="auto",
                     help="auto: online if a key is configured and the server answers within "
                          f"{tracking.PROBE_SECONDS:g} s, else offline (default: auto)")
    cmd.add_argument("--window", type=int, default=500,
                     help="moving-average window of the plots, shortened for short runs (default: 500)")
    cmd.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    cmd.add_argument("--publish", action="store_true",
                     help="also log the trained agent as a W&B artifact with a model card (agent/ in the "
                          "run folder; load it back with qlearn_helpers.command.publish.load_agent)")
    sweep = commands.add_parser(
        "sweep", allow_abbrev=False, help="write a W&B Sweep configuration",
        description="Write a W&B Sweep configuration shipped with the course, and say how to start it. "
                    "An existing file is kept unless --force.")
    sweep.add_argument("path", nargs="?", default=".",
                       help="a folder (ending in / if it is to be one) or a .yaml file (default: here)")
    sweep.add_argument("--name", default=sweeps.DEFAULT, choices=sweeps.sweep_names())
    sweep.add_argument("--force", action="store_true", help="overwrite an existing file")
    return parser


def config_from_args(args: argparse.Namespace) -> Config:
    """The preset's Config with every flag that was given applied (validated)."""
    overrides = {f.name: getattr(args, f.name) for f in dataclasses.fields(Config)
                 if getattr(args, f.name, None) is not None}
    if "eval_seed" in overrides:  # nargs="+" of seeds and ranges: count, then flatten
        total = sum(len(seeds) for seeds in overrides["eval_seed"])
        if total > MAX_EVAL_EPISODES:
            raise QLearnError(f"eval_seed must hold at most {MAX_EVAL_EPISODES:,} seeds in all, "
                              f"got {total:,}")
        overrides["eval_seed"] = [seed for seeds in overrides["eval_seed"] for seed in seeds]
    return PRESETS[args.preset](**overrides)


def write_plots(run: RunFolder, result: TrainingResult, window: int) -> dict[str, Path]:
    """The three moving-average plots as PNGs; returns {stem: path}."""
    from ..course.plots import training_figures

    return {stem: run.write(f"{stem}.png", lambda f, fig=fig: fig.savefig(f, format="png", dpi=100))
            for stem, fig in training_figures(result, window).items()}


def write_gif(run: RunFolder, config: Config, options: Mapping[str, object],
              Qtable: np.ndarray) -> tuple[Path | None, int, str | None]:
    """greedy_path.gif of the greedy path; returns (path or None, frames, note or None)."""
    try:
        env = open_env(config.env_id, options, render_mode="rgb_array")
    except QLearnError as err:
        return None, 0, f"note: no GIF written: {err}"
    try:
        recording = greedy_frames(env, Qtable, config.max_steps,
                                  seed=config.eval_seed[0] if config.eval_seed else config.seed,
                                  max_frames=MAX_GIF_FRAMES)
        fps = env.metadata.get("render_fps") or 4
    finally:
        env.close()
    path = run.write("greedy_path.gif", lambda f: save_gif(recording.frames, f, fps=fps))
    return path, len(recording.frames), f"note: the GIF {recording.note}" if recording.note else None


def log_to_wandb(run: RunFolder, mode: str, config: Config, options: Mapping[str, object], algorithm: str,
                 result: TrainingResult, pngs: Mapping[str, Path], gif: Path | None,
                 evaluation: tuple[float, float], agent: tuple[Path, dict] | None = None
                 ) -> tuple[str, str | None, str | None]:
    """Log the run to W&B (an online failure falls back to offline), and the agent if one is given.

    Returns (mode, the sync command or None, the agent's artifact name or None).
    """
    start = dict(directory=str(run.path), name=run.path.name, algorithm=algorithm, env_options=options)
    try:
        wb = tracking.start_run(config, mode, **start)
    except Exception as err:  # nothing that goes wrong in W&B may cost the run
        if mode != "online":
            raise
        print(f"note: W&B online failed ({type(err).__name__}: {err}); saving the W&B run offline",
            file=sys.stderr)
        mode, wb = "offline", tracking.start_run(config, "offline", **start)
    try:
        tracking.log_training(wb, result)
        tracking.log_results(wb, figures=pngs, gif_path=gif, Qtable=result.Qtable, evaluation=evaluation,
                             q_table_path=run.path / "q_table.npy")
        name = None
        if agent is not None:
            from .publish import log_agent

            name = log_agent(wb, *agent)
        sync = tracking.sync_command(wb)
    finally:
        wb.finish()
    return mode, sync, name


def _matplotlib_home():
    """Give matplotlib a temporary config folder when HOME cannot hold one (it would warn twice)."""
    if os.environ.get("MPLCONFIGDIR"):
        return
    target = Path(os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config", "matplotlib")
    try:
        target.mkdir(parents=True, exist_ok=True)
        if os.access(target, os.W_OK):
            return
    except OSError:
        pass
    folder = tempfile.mkdtemp(prefix="qlearn-matplotlib-")
    atexit.register(shutil.rmtree, folder, True)
    os.environ["MPLCONFIGDIR"] = folder


def run_train(args: argparse.Namespace, signals: Signals) -> int:
    """Everything `train` does, in order; returns the exit status."""
    config = config_from_args(args)
    given = env_options(args.env_option)
    options = seeded_options(config.env_id, given, config.seed)  # a random map comes from --seed
    window = check_range("window", args.window, 1, MAX_EPISODES, integer=True)
    check_eval_budget(config.n_eval_episodes, config.max_steps)
    env = open_env(config.env_id, options)
    note = seeded_map_note(config, given, options)
    if note:
        print(note, file=sys.stderr)
    try:
        return _train_and_keep(args, signals, config, options, window, env)
    finally:
        env.close()


def _train_and_keep(args, signals, config, options, window, env):
    plan = tracking.plan(args.wandb)
    if args.publish and plan.mode == "disabled":
        raise QLearnError("--publish logs the agent to W&B, which is disabled here: use --wandb auto, "
                          "offline or online (and no WANDB_MODE=disabled)")
    if plan.note:
        print(plan.note, file=sys.stderr)
    steps = [*STEPS[:-1], "agent", STEPS[-1]] if args.publish else list(STEPS)
    summary = {
        "mean_reward": None, "std_reward": None, "n_eval_episodes": config.n_eval_episodes,
        "episodes_trained": 0, "interrupted": False, "not_done": steps, "env_steps": 0,
        "train_seconds": None, "algorithm": args.algorithm, "env_id": config.env_id,
        "env_options": options, "wandb_mode": plan.mode,
    }
    run = RunFolder.create(args.out, config, args.algorithm, signals, summary)  # the last check
    world = GuardedWorld(env)  # the world's own error stops training early instead of losing it
    try:
        run.write_json("config.json", {**config.to_dict(), "algorithm": args.algorithm,
                                       "env_options": options})
        started = time.perf_counter()
        result = train(world, config, progress=not args.no_progress, algorithm=args.algorithm)
    except BaseException:  # stopped before train() could return anything: nothing to keep
        shutil.rmtree(run.path, ignore_errors=True)
        raise
    step, sync, agent_name = "training", None, None
    try:  # from here on, a stop keeps the folder and says in summary.json where it came
        episodes = int(len(result.episode_returns))
        summary.update(episodes_trained=episodes, env_steps=int(len(result.training_error)),
                       train_seconds=round(time.perf_counter() - started, 3))
        failure = world.failure()
        if failure:
            summary["failed"] = failure
        elif result.interrupted:
            summary["interrupted"] = "training"
            print(f"interrupted: keeping the {episodes} finished episodes", file=sys.stderr)
        else:
            summary["not_done"].remove("training")
        run.write("q_table.npy", lambda f: np.save(f, result.Qtable))
        run.save_summary()
        if failure:
            return _keep_what_the_world_left(run, result, window, failure)
        step = "evaluation"
        mean, std = evaluate_agent(env, config.max_steps, config.n_eval_episodes, result.Qtable,
                                   config.eval_seed)
        print(f"mean_reward={mean:.2f} ± {std:.2f} over {config.n_eval_episodes} greedy episodes")
        run.done(step, mean_reward=mean, std_reward=std)
        step = "plots"
        pngs = write_plots(run, result, window)
        run.done(step)
        step = "gif"
        gif, frames, note = write_gif(run, config, options, result.Qtable)
        if note:
            print(note, file=sys.stderr)
        run.done(step, gif_frames=frames, gif_note=note)
        agent = None
        if args.publish:
            step = "agent"
            agent = _write_agent(run, config, options, args.algorithm, result, gif)
            run.done(step)
        step = "wandb"
        if plan.mode != "disabled":
            try:
                mode, sync, agent_name = log_to_wandb(run, plan.mode, config, options, args.algorithm,
                                                      result, pngs, gif, (mean, std), agent)
                run.done(step, wandb_mode=mode, agent_artifact=agent_name)
            except Exception as err:  # W&B never costs the run: the folder is complete already
                print(f"note: no W&B run written ({type(err).__name__}: {err})", file=sys.stderr)
                summary["wandb_mode"] = "failed"
                run.save_summary()
        else:
            run.done(step)
    except KeyboardInterrupt as stop:
        signals.settle()
        if summary["not_done"]:  # else the stop came as the last step was recorded: nothing lost
            summary["interrupted"] = step
            _save_if_possible(run)
            print(f"qlearn train: interrupted during {step}; {run.path} keeps what was finished",
                file=sys.stderr)
            return 128 + getattr(stop, "signum", signal.SIGINT)
    except OSError as err:  # a full disk, say: keep what was written and say what was not
        signals.settle()
        summary["failed"] = {"step": step, "error": err.strerror or str(err)}
        _save_if_possible(run)
        print(f"qlearn train: error during {step}: {err.strerror or err}; summary.json says what "
              "was done", file=sys.stderr)
        return 1
    except Exception as err:  # the world raised while it was evaluated or drawn, say: keep the rest
        signals.settle()
        summary["failed"] = {"step": step, "error": f"{type(err).__name__}: {one_line(err)}"}
        _save_if_possible(run)
        print(f"qlearn train: error during {step}: {type(err).__name__}: {one_line(err)}; {run.path} "
              "keeps what was finished, and summary.json says what", file=sys.stderr)
        return 1

    signals.settle()  # everything is done: a signal now must not turn it into a failure
    print(f"run folder: {run.path}")
    for path in sorted(run.path.iterdir()):
        if path.is_file() and not path.name.startswith("."):
            print(f"  {path.name}")
    if sync:
        print(f"W&B run saved offline; upload it with: {sync}")
    if agent_name:
        where = "saved offline (the wandb sync above uploads it)" if sync else "published"
        print(f"agent {where} as the W&B artifact {agent_name}, and kept in agent/ of the run folder; load "
              f"it in Python with qlearn_helpers.command.publish.load_agent({str(run.path)!r})")
    return 0


def _keep_what_the_world_left(run, result, window, failure):
    """After the world raised in training: the plots of the finished episodes; one line; status 1."""
    episodes = len(result.episode_returns)
    if episodes:
        write_plots(run, result, window)
        run.done("plots")
    kept = "q_table.npy, the plots and summary.json" if episodes else "q_table.npy and summary.json"
    print(f"qlearn train: error: the world raised in episode {failure['episode']} of training "
          f"({failure['error']}); {run.path} keeps the {episodes} finished episodes: {kept}",
          file=sys.stderr)
    return 1


def _write_agent(run, config, options, algorithm, result, gif):
    """The agent folder of --publish (agent/ in the run folder): (its path, its card)."""
    from .publish import agent_card, write_agent

    card = agent_card(result.Qtable, config, algorithm=algorithm, env_options=options,
                      episodes_trained=len(result.episode_returns),
                      replay="greedy_path.gif" if gif else None)
    folder = write_agent(run.path / "agent", result.Qtable, card, gif,
                         write=lambda name, fill: run.write(f"agent/{name}", fill))
    return folder, card


def _save_if_possible(run):
    try:
        run.save_summary()
    except OSError:
        pass  # the message on stderr says what went wrong


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of `python -m qlearn_helpers` and `qlearn`; returns the exit status.

    Called as a program (argv None), it ignores Ctrl-C and SIGTERM once it is done;
    called with argv, it gives the caller's signal handlers back.
    """
    args = build_parser().parse_args(argv)
    if args.command == "sweep":
        try:
            written = sweeps.write_sweep_config(args.path, args.name, force=args.force)
        except QLearnError as err:
            print(f"qlearn sweep: error: {err}", file=sys.stderr)
            return 2
        print(f"wrote {written}; start the sweep with: wandb sweep {shlex.quote(str(written))}")
        return 0
    _matplotlib_home()
    streams = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = UnfailingStream(sys.stdout), UnfailingStream(sys.stderr)
    try:
        with Signals(restore=argv is not None) as signals:
            try:
                return run_train(args, signals)
            except QLearnError as err:
                print(f"qlearn train: error: {err}", file=sys.stderr)
                return 2
            except KeyboardInterrupt as stop:
                print("qlearn train: interrupted before training finished anything; nothing kept",
                    file=sys.stderr)
                return 128 + getattr(stop, "signum", signal.SIGINT)
            except OSError as err:
                print(f"qlearn train: error: {err}", file=sys.stderr)
                return 1
            except Exception as err:  # nothing the command does may end in a traceback
                print(f"qlearn train: error: {type(err).__name__}: {one_line(err)}", file=sys.stderr)
                return 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout, sys.stderr = streams
