"""The train command under bad input and faults (issue 11): refuse early, never hang, never lose a run.

Every case runs the real command (in this process through `main`, or as a
subprocess when signals, HOME or imports are what is tested) and checks the exit
status, that stderr is one line without a traceback, and what is on disk. W&B
only ever talks to local ports: a closed one (9) or one that accepts and never
answers. Time bounds are generous; they catch a hang, not a slow machine.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from qlearn_helpers.command.cli import main
from qlearn_helpers.command.run_folder import RunFolder
from qlearn_helpers.command.signals import Signals, Stopped

KEY = "k" * 40
CLOSED = "http://127.0.0.1:9"
TINY = ["--episodes", "30", "--no-progress", "--seed", "3"]
AS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0


@pytest.fixture
def home(tmp_path):
    folder = tmp_path / "home"
    folder.mkdir()
    return folder


def cli_env(home, **changes):
    """The test environment (W&B offline, its server a closed port) with a fresh HOME and changes."""
    env = {**os.environ, "HOME": str(home)}
    for name, value in changes.items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    return env


def run_cli(*args, env, timeout=120):
    started = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "qlearn_helpers", "train", *args], env=env,
                          capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    return proc, time.perf_counter() - started


def lines(text):
    return [line for line in text.splitlines() if line.strip()]


def the_folder(out):
    [folder] = [p for p in Path(out).iterdir() if p.is_dir()]
    return folder


def summary_of(folder):
    return json.loads((folder / "summary.json").read_text())


def assert_no_partial_files(folder):
    assert not list(folder.glob(".*.partial")), "a file was left half written"


def assert_complete(folder, *, wandb=True):
    names = {p.name for p in folder.iterdir()}
    assert {"config.json", "summary.json", "q_table.npy", "episode_reward.png", "episode_length.png",
            "training_error.png", "greedy_path.gif"} <= names
    assert np.load(folder / "q_table.npy").shape == (48, 4)
    assert iio.imread(folder / "greedy_path.gif", index=None).ndim == 4
    assert_no_partial_files(folder)
    if wandb:
        [offline] = (folder / "wandb").glob("offline-run-*")
        assert list(offline.glob("*.wandb"))


# ---------------------------------------------------------------- refused before training

@pytest.fixture
def empty_out(tmp_path):
    """Where runs would go; a refused command must leave it empty."""
    out = tmp_path / "runs"
    out.mkdir()
    return out


def refused(capsys, argv, out):
    """Run main(argv): status 2, one line on stderr, nothing written under out."""
    try:
        status = main(["train", "--out", str(out), "--no-progress", *argv])
    except SystemExit as exit_:  # argparse refuses unparsable values itself
        status = exit_.code
    err = capsys.readouterr().err
    assert status == 2, err
    assert len(lines(err)) == 1 and "Traceback" not in err, err
    assert not list(out.iterdir()), "a refused command wrote a run folder"
    return err


@pytest.mark.parametrize("argv, words", [
    (["--window", "0"], "window must be an integer in [1, 10,000,000], got 0"),
    (["--window", "-3"], "window must be an integer"),
    (["--episodes", str(10**30)], "n_training_episodes must be an integer in [1, 10,000,000]"),
    (["--episodes", str(2**63)], "n_training_episodes must be an integer in [1, 10,000,000]"),
    (["--episodes", "2000000"], "n_training_episodes x max_steps must be at most 100,000,000 (training "
                                "keeps 8 bytes a step: at most 800 MB), got 2,000,000 x 99"),
    (["--eval-episodes", str(10**30)], "n_eval_episodes must be an integer in [1, 1,000,000]"),
    (["--seed", str(2**64)], "seed must be an integer in [0,"),
    (["--max-steps", str(10**30)], "max_steps must be an integer in [1, 1,000,000]"),
    (["--decay-rate", "inf"], "decay_rate must be a finite number, got inf"),
    (["--learning-rate", "nan"], "learning_rate must be a finite number, got nan"),
    (["--initial-value=-inf"], "initial_value must be a finite number"),
    (["--min-epsilon", "0.5", "--max-epsilon", "0.1"], "min_epsilon must be <= max_epsilon"),
    (["--eval-seed", "1", "2"], "eval_seed must be empty or hold at least n_eval_episodes=100 seeds, got 2"),
    (["--eval-seed", "0..99999999999"], "a range holds at most 1,000,000 seeds"),
    (["--eval-seed", "seven"], "expected a seed or a range such as 0..99"),
    (["--eval-seed", "5..3"], "a range must go up, such as 0..99; '5..3' is empty"),
    (["--eval-seed", "0..-1"], "'0..-1' is empty"),
    (["--eval-episodes", "1", "--eval-seed", "0..999999", "0..999999", "7"],
     "eval_seed must hold at most 1,000,000 seeds in all, got 2,000,001"),
    (["--episodes", "10", "--max-steps", "1000000"],
     "n_eval_episodes x max_steps must be at most 10,000,000"),
    (["--env-option", "is_slippery"], "env option must look like KEY=VALUE"),
    (["--env-option", "=true"], "env option must look like KEY=VALUE"),
    (["--env-option", "bogus=1"], "CliffWalking-v1 has no option 'bogus'; its options are is_slippery"),
    (["--env-option", "is_slippery=no"], "env option is_slippery must be true or false, got 'no'"),
    (["--env-option", "is_slippery=2"], "env option is_slippery must be true or false, got 2"),
    (["--env-option", "is_slippery=nan"], "env option is_slippery must be true or false, got nan"),
    (["--env", "FrozenLake-v1", "--env-option", "success_rate=nan"],
     "env option success_rate must be a finite number, got nan"),
    (["--env", "FrozenLake-v1", "--env-option", "success_rate=5"],
     "env option success_rate (a probability) must be in [0, 1], got 5"),
    (["--env", "FrozenLake-v1", "--env-option", "success_rate=-0.5"], "must be in [0, 1], got -0.5"),
    (["--env", "Taxi-v4", "--env-option", "rainy_probability=7"],
     "env option rainy_probability (a probability) must be in [0, 1], got 7"),
    (["--env", "Pendulum-v1", "--env-option", "bins=6"],
     "env_id 'Pendulum-v1' has Box observations and Box actions"),
    (["--env", "Blackjack-v1"], "observes a tuple, Tuple(Discrete(32), Discrete(11), Discrete(2))"),
    (["--env-option", "render_mode=human"], "render_mode is chosen by the command"),
    (["--env", "FrozenLake-v1", "--env-option", "map_name=9x9"], "env option refused by FrozenLake-v1"),
    (["--env", "this:Nothing-v0"], "names a module to import"),
    (["--env", "Nowhere-v3"], "Toy-text ids"),
    (["--algorithm", "monte_carlo"], "invalid choice"),
    (["--wandb", "cloud"], "invalid choice"),
])
def test_bad_values_are_refused_before_training(capsys, empty_out, argv, words):
    err = refused(capsys, ["--wandb", "disabled", *argv], empty_out)
    assert words in err


def test_out_that_is_a_file_under_a_file_or_unwritable(capsys, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("not a folder")
    assert "out: cannot write a run folder in" in refused_out(capsys, afile)
    assert "File exists" in refused_out(capsys, afile)
    assert "Not a directory" in refused_out(capsys, afile / "sub")
    if AS_ROOT:  # root writes wherever a permission bit would forbid it; sysfs refuses even root
        unwritable = Path("/sys/qlearn-test")
    else:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        unwritable = locked / "runs"
    assert "out: cannot write a run folder" in refused_out(capsys, unwritable)
    assert not unwritable.exists() and afile.read_text() == "not a folder"


def refused_out(capsys, out):
    """main() with --out out: status 2 and one line (out may be a file, so it is not listed)."""
    status = main(["train", "--out", str(out), "--no-progress", "--wandb", "disabled", *TINY])
    err = capsys.readouterr().err
    assert status == 2 and len(lines(err)) == 1 and "Traceback" not in err, err
    return err


@pytest.mark.parametrize("env, argv, words", [
    ({"WANDB_MODE": "cloud"}, ["--wandb", "offline"], "WANDB_MODE must be one of online, offline, disabled"),
    ({"WANDB_CONSOLE": "bogus"}, ["--wandb", "offline"], "W&B refuses its WANDB_* environment variables"),
    ({"WANDB_MODE": None}, ["--wandb", "online"], "needs a key: run `wandb login`"),
    ({"WANDB_MODE": None, "WANDB_API_KEY": "garbage"}, ["--wandb", "online"], "malformed"),
    ({"WANDB_MODE": None, "WANDB_API_KEY": KEY}, ["--wandb", "online"], f"no answer from {CLOSED}"),
])
def test_wandb_settings_that_cannot_work_are_refused_before_training(capsys, monkeypatch, empty_out,
                                                                    tmp_path, env, argv, words):
    monkeypatch.setenv("HOME", str(tmp_path))  # no ~/.netrc
    for name, value in env.items():
        if value is None:
            monkeypatch.delenv(name, raising=False)
        else:
            monkeypatch.setenv(name, value)
    started = time.perf_counter()
    assert words in refused(capsys, [*TINY, *argv], empty_out)
    assert time.perf_counter() - started < 30


class SilentServer:
    """A local port that accepts connections and never answers."""

    def __init__(self):
        self.socket = socket.socket()
        self.socket.bind(("127.0.0.1", 0))
        self.socket.listen(16)
        self.url = f"http://127.0.0.1:{self.socket.getsockname()[1]}"
        self.connections = []
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self):
        try:
            while True:
                self.connections.append(self.socket.accept())
        except OSError:  # closed
            pass


@pytest.fixture
def silent_server():
    server = SilentServer()
    yield server
    server.socket.close()


def test_online_with_a_server_that_never_answers_fails_early(home, tmp_path, silent_server):
    proc, seconds = run_cli(*TINY, "--wandb", "online", "--out", str(tmp_path / "runs"),
                            env=cli_env(home, WANDB_MODE=None, WANDB_API_KEY=KEY,
                                        WANDB_BASE_URL=silent_server.url))
    assert proc.returncode == 2 and lines(proc.stderr) == [
        f"qlearn train: error: wandb mode 'online': no answer from {silent_server.url} (timed out); "
        "use --wandb offline and `wandb sync` later"]
    assert seconds < 60 and not (tmp_path / "runs").exists()


def test_a_module_colon_name_id_never_imports_the_module(home, tmp_path):
    proc, _ = run_cli("--env", "this:Nothing-v0", "--out", str(tmp_path / "runs"), env=cli_env(home))
    assert proc.returncode == 2 and proc.stdout == "", "the module was imported (it prints on import)"
    assert len(lines(proc.stderr)) == 1 and "names a module to import" in proc.stderr


# ---------------------------------------------------------------- W&B never blocks or crashes a run

def test_a_key_and_no_server_falls_back_to_offline_quickly_and_keeps_the_run(home, tmp_path):
    out = tmp_path / "runs"
    proc, seconds = run_cli(*TINY, "--episodes", "300", "--seed", "5", "--wandb", "auto", "--out", str(out),
                            env=cli_env(home, WANDB_MODE=None, WANDB_API_KEY=KEY))
    assert proc.returncode == 0, proc.stderr
    assert lines(proc.stderr) == [f"note: W&B runs offline (no answer from {CLOSED} ([Errno 111] "
                                  "Connection refused)); upload the run later with wandb sync"]
    folder = the_folder(out)
    assert_complete(folder)
    assert summary_of(folder)["wandb_mode"] == "offline" and "wandb sync" in proc.stdout
    assert seconds < 60  # it used to wait ~95 s and then fail
    # W&B's caches, staging area and logs stayed in the run folder, not in HOME
    assert not (home / ".cache" / "wandb").exists() and not (home / ".local").exists()
    assert list((folder / "wandb" / "cache").rglob("core-debug-*.log"))


def test_a_server_that_never_answers_costs_auto_a_few_seconds(home, tmp_path, silent_server):
    out = tmp_path / "runs"
    proc, seconds = run_cli(*TINY, "--episodes", "300", "--seed", "5", "--wandb", "auto", "--out", str(out),
                            env=cli_env(home, WANDB_MODE=None, WANDB_API_KEY=KEY,
                                        WANDB_BASE_URL=silent_server.url))
    assert proc.returncode == 0, proc.stderr
    assert lines(proc.stderr) == [f"note: W&B runs offline (no answer from {silent_server.url} (timed out)); "
                                  "upload the run later with wandb sync"]
    assert_complete(the_folder(out))
    assert seconds < 90


def test_a_malformed_key_runs_offline_with_auto(home, tmp_path):
    out = tmp_path / "runs"
    proc, _ = run_cli(*TINY, "--wandb", "auto", "--out", str(out),
                      env=cli_env(home, WANDB_MODE=None, WANDB_API_KEY="garbage"))
    assert proc.returncode == 0, proc.stderr
    assert [line for line in lines(proc.stderr) if "W&B" in line] == [
        "note: W&B runs offline (the key in WANDB_API_KEY is malformed: it has 7 characters, W&B keys "
        "have 40 or more); upload the run later with wandb sync"]
    assert "garbage" not in proc.stderr + proc.stdout
    assert summary_of(the_folder(out))["wandb_mode"] == "offline"


@pytest.mark.parametrize("kind", ["a file", "unwritable"])
def test_an_unusable_home_never_costs_the_run(tmp_path, kind):
    if kind == "a file":
        home = tmp_path / "home"
        home.write_text("not a folder")
    elif AS_ROOT:
        home = Path("/sys")  # root may write everywhere else
    else:
        home = tmp_path / "home"
        home.mkdir()
        home.chmod(0o500)
    out = tmp_path / "runs"
    proc, _ = run_cli(*TINY, "--episodes", "300", "--seed", "5", "--wandb", "offline", "--out", str(out),
                      env=cli_env(home, WANDB_MODE=None))
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == "", "no warnings from matplotlib or W&B"
    assert_complete(the_folder(out))


# ---------------------------------------------------------------- Ctrl-C and SIGTERM keep the run

def start_cli(*args, env):
    """The command in its own process group, so that a signal reaches it as Ctrl-C does in a terminal."""
    return subprocess.Popen([sys.executable, "-m", "qlearn_helpers", "train", *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            stdin=subprocess.DEVNULL, start_new_session=True)


def when_written(out, name, proc, timeout=90):
    """Wait until some run folder under out holds the file name; returns the folder."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        found = list(Path(out).glob(f"*/{name}"))
        if found:
            return found[0].parent
        assert proc.poll() is None, f"the command ended before writing {name}: {proc.communicate()}"
        time.sleep(0.01)
    raise AssertionError(f"{name} not written within {timeout} s")


def stop(proc, signum, after=0.0):
    time.sleep(after)
    os.killpg(proc.pid, signum)


def finish(proc, timeout=90):
    stdout, stderr = proc.communicate(timeout=timeout)
    assert "Traceback" not in stderr, stderr
    return proc.returncode, stdout, stderr


LONG_TRAINING = ["--episodes", "1000000", "--no-progress", "--seed", "1"]
# With discount 0 every move looks alike to the greedy policy: it walks up into the wall and stays
# there, so each evaluation episode takes all max_steps: 100 x 100,000 steps, over a minute.
LOOPING = ["--episodes", "1", "--discount-factor", "0", "--max-steps", "100000", "--no-progress"]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_stop_during_training_ends_training_and_keeps_everything(home, tmp_path, signum):
    out = tmp_path / "runs"
    wandb = "offline" if signum == signal.SIGINT else "disabled"  # W&B once is enough
    proc = start_cli(*LONG_TRAINING, "--wandb", wandb, "--out", str(out), env=cli_env(home))
    when_written(out, "config.json", proc)
    stop(proc, signum, after=1.0)
    status, stdout, stderr = finish(proc)
    assert status == 0, stderr
    assert "interrupted: keeping the" in stderr and "mean_reward=" in stdout
    folder = the_folder(out)
    assert_complete(folder, wandb=wandb == "offline")
    summary = summary_of(folder)
    assert summary["interrupted"] == "training" and summary["not_done"] == ["training"]
    assert summary["signals"] == [signal.Signals(signum).name]
    assert 0 < summary["episodes_trained"] < 10_000_000 and summary["mean_reward"] is not None


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_stop_during_evaluation_keeps_the_q_table_and_says_what_was_not_done(home, tmp_path, signum):
    out = tmp_path / "runs"
    proc = start_cli(*LOOPING, "--wandb", "disabled", "--out", str(out), env=cli_env(home))
    when_written(out, "q_table.npy", proc)
    stop(proc, signum, after=0.3)
    status, stdout, stderr = finish(proc)
    assert status == 128 + signum
    assert lines(stderr)[-1].startswith("qlearn train: interrupted during evaluation; ")
    folder = the_folder(out)
    assert {p.name for p in folder.iterdir()} == {"config.json", "q_table.npy", "summary.json"}
    summary = summary_of(folder)
    assert summary["interrupted"] == "evaluation" and summary["mean_reward"] is None
    assert summary["not_done"] == ["evaluation", "plots", "gif", "wandb"]
    assert summary["episodes_trained"] == 1 and np.load(folder / "q_table.npy").shape == (48, 4)


def test_ctrl_c_while_the_gif_renders_leaves_no_gif(home, tmp_path):
    # On the slippery cliff the path never loops for sure, so the GIF records its 100 frames (~1.5 s).
    out = tmp_path / "runs"
    proc = start_cli("--episodes", "20", "--discount-factor", "0", "--max-steps", "500", "--no-progress",
                     "--env-option", "is_slippery=true", "--wandb", "disabled", "--out", str(out),
                     env=cli_env(home))
    folder = when_written(out, "training_error.png", proc)
    stop(proc, signal.SIGINT, after=0.2)
    status, _, stderr = finish(proc)
    assert status == 130, stderr
    assert not (folder / "greedy_path.gif").exists()
    assert_no_partial_files(folder)
    summary = summary_of(folder)
    assert summary["interrupted"] == "gif" and summary["not_done"] == ["gif", "wandb"]
    assert summary["mean_reward"] is not None and (folder / "training_error.png").stat().st_size > 0


def test_a_stop_while_wandb_logs_keeps_every_file(home, tmp_path):
    signum = signal.SIGINT
    out = tmp_path / "runs"
    proc = start_cli(*TINY, "--wandb", "offline", "--out", str(out), env=cli_env(home))
    folder = when_written(out, "greedy_path.gif", proc)
    stop(proc, signum, after=0.3)
    status, _, stderr = finish(proc, timeout=60)  # W&B must not hold the process up
    if status == 0:
        pytest.fail("W&B finished before the signal came; the test needs a longer W&B step")
    assert status == 128 + signum, stderr
    assert_complete(folder, wandb=False)
    summary = summary_of(folder)
    assert summary["interrupted"] == "wandb" and summary["not_done"] == ["wandb"]


def test_a_second_and_third_ctrl_c_are_handled(home, tmp_path):
    out = tmp_path / "runs"
    proc = start_cli("--episodes", "1000", "--discount-factor", "0", "--max-steps", "100000",
                     "--no-progress", "--wandb", "disabled", "--out", str(out), env=cli_env(home))
    when_written(out, "config.json", proc)
    stop(proc, signal.SIGINT, after=1.0)  # ends training early
    folder = when_written(out, "q_table.npy", proc)
    for _ in range(3):  # then stop the evaluation, and keep pressing while it writes
        stop(proc, signal.SIGINT, after=0.02)
    status, _, stderr = finish(proc)
    assert status == 130, stderr
    summary = summary_of(folder)
    assert summary["interrupted"] == "evaluation" and summary["not_done"][:2] == ["training", "evaluation"]
    assert summary["signals"][:2] == ["SIGINT", "SIGINT"]
    assert_no_partial_files(folder)


def test_a_stop_before_training_starts_leaves_nothing(home, tmp_path, silent_server):
    out = tmp_path / "runs"
    proc = start_cli(*TINY, "--wandb", "auto", "--out", str(out),
                     env=cli_env(home, WANDB_MODE=None, WANDB_API_KEY=KEY, WANDB_BASE_URL=silent_server.url))
    deadline = time.time() + 60
    while not silent_server.connections and time.time() < deadline:  # W&B's server is being asked
        time.sleep(0.01)
    stop(proc, signal.SIGTERM, after=0.2)
    status, _, stderr = finish(proc)
    assert status == 143 and lines(stderr) == [
        "qlearn train: interrupted before training finished anything; nothing kept"]
    assert not out.exists() or not list(out.iterdir())


# ---------------------------------------------------------------- atomic writes, in this process

def test_a_write_interrupted_halfway_leaves_neither_file_nor_partial(tmp_path):
    with Signals() as signals:
        run = RunFolder(tmp_path, signals, {})

        def half_then_ctrl_c(file):
            file.write(b"GIF89a half")
            raise KeyboardInterrupt
        with pytest.raises(KeyboardInterrupt):
            run.write("greedy_path.gif", half_then_ctrl_c)
    assert list(tmp_path.iterdir()) == []


def test_a_real_signal_during_a_write_waits_until_the_file_is_complete(tmp_path):
    with Signals() as signals:
        run = RunFolder(tmp_path, signals, {"not_done": []})

        def write_and_get_interrupted(file):
            file.write(b"first half, ")
            os.kill(os.getpid(), signal.SIGINT)  # Python runs the handler right here
            file.write(b"second half")
        with pytest.raises(Stopped) as stopped:
            run.write("summary.txt", write_and_get_interrupted)
        assert stopped.value.signum == signal.SIGINT and signals.received == [signal.SIGINT]
    assert (tmp_path / "summary.txt").read_bytes() == b"first half, second half"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handlers restored


# ---------------------------------------------------------------- the API refuses in one clear error

def _api_cases():
    from qlearn_helpers import (
        Config,
        evaluate_agent,
        initialize_q_table,
        make_env,
        train,
    )
    from qlearn_helpers.course.many_runs import evaluate_many, train_many
    from qlearn_helpers.course.oracle import value_iteration

    env, Q, cfg = make_env(), np.zeros((48, 4)), Config(n_training_episodes=5)
    looping = np.zeros((48, 4))
    looping[:, 0] = 1  # always up: the wall holds the agent for ever
    frozen = np.zeros((48, 4))
    frozen.flags.writeable = False
    cartpole = make_env("CartPole-v1", bins=6)
    return [
        (lambda: train(env, None), "config must be a Config"),
        (lambda: train(env, {"n_training_episodes": 5}), "config must be a Config"),
        (lambda: train(None, cfg), "env must be an environment with Discrete observations and actions"),
        (lambda: train(env, cfg, frozen), "Qtable is read-only"),
        (lambda: evaluate_agent(None, 99, 3, Q, None), "env must be an environment"),
        (lambda: evaluate_agent(env, 10**6, 10**6, looping, None),
         "n_eval_episodes x max_steps must be at most 10,000,000"),
        (lambda: evaluate_agent(env, 99, 3, Q, np.array(5)), "seed must be a list of reset seeds"),
        (lambda: evaluate_many("CliffWalking-v1", looping, 10**6, 10**6),
         "n_episodes x max_steps must be at most 10,000,000"),
        (lambda: evaluate_many("CliffWalking-v1", np.zeros((10**4, 48, 4)), 1000, 10**4),
         "runs x n_episodes x max_steps must be at most 1,000,000,000"),
        (lambda: evaluate_many("CliffWalking-v1", Q, 3, 99, seed=-1), "seed must be an integer in [0,"),
        (lambda: evaluate_many("CliffWalking-v1", Q, 3, 99, seed=1.5), "seed must be an integer, got 1.5"),
        (lambda: evaluate_many("CliffWalking-v1", Q, 3, 99, seed="a"), "seed must be an integer, got 'a'"),
        (lambda: evaluate_many("CliffWalking-v1", Q, 3, 99, bogus=1), "has no option 'bogus'"),
        (lambda: evaluate_many("CartPole-v1", np.zeros((1296, 2)), 3, 99, bins=6),
         "CartPole-v1 has no transition table P"),
        (lambda: train_many("CliffWalking-v1", None, 2), "config must be a Config"),
        (lambda: train_many("CliffWalking-v1", cfg, 2, bogus=1), "has no option 'bogus'; its options are"),
        (lambda: train_many("CartPole-v1", cfg, 2, bins=6), "CartPole-v1 has no transition table P"),
        (lambda: train_many("CliffWalking-v1", cfg, 10**7),
         "train_many would need about 31.5 GB (n_runs x (16 bytes x n_training_episodes"),
        (lambda: value_iteration(None, 0.9), "env must be an environment"),
        (lambda: value_iteration(cartpole, 0.9), "CartPole-v1 has no transition table P"),
        (lambda: value_iteration(env, 0.9, tol=-1), "tol must be a finite number > 0, got -1"),
        (lambda: value_iteration(env, 0.9, tol=0), "tol must be a finite number > 0, got 0"),
        (lambda: value_iteration(env, 0.9, tol=float("nan")), "tol must be a finite number, got nan"),
        (lambda: make_env("CliffWalking-v1", render_mode=5), "render_mode must be None, 'ansi'"),
        (lambda: make_env("CliffWalking-v1", bogus=1), "CliffWalking-v1 has no option 'bogus'"),
        (lambda: make_env("FrozenLake-v1", is_slippery="no"), "is_slippery must be true or false"),
        (lambda: initialize_q_table(10**12, 4), "state_space must be an integer in [1, 10,000,000]"),
        (lambda: initialize_q_table(10**5, 10**3), "a Q-table may hold at most 10,000,000 cells"),
        (lambda: Config(eval_seed=range(10**9), n_eval_episodes=1), "eval_seed must hold at most 1,000,000"),
    ]


def test_the_api_refuses_bad_input_quickly_with_one_clear_error():
    from qlearn_helpers import QLearnError

    for call, words in _api_cases():
        started = time.perf_counter()
        with pytest.raises(QLearnError) as caught:
            call()
        assert words in str(caught.value)
        assert time.perf_counter() - started < 10, f"{words!r} took too long to refuse"


# ---------------------------------------------------------------- python -m qlearn_helpers sweep

def run_sweeps(*args):
    return subprocess.run([sys.executable, "-m", "qlearn_helpers", "sweep", *args], capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL)


def test_sweeps_refuses_a_bad_path_and_keeps_an_existing_file(tmp_path):
    for bad in (tmp_path / "nowhere" / "x.yaml", tmp_path / "afile" / "x.yaml"):
        (tmp_path / "afile").write_text("a file")
        proc = run_sweeps(str(bad))
        assert proc.returncode == 2 and len(lines(proc.stderr)) == 1 and "Traceback" not in proc.stderr
        assert f"cannot write {bad}" in proc.stderr
    mine = tmp_path / "mine.yaml"
    mine.write_text("my own sweep\n")
    proc = run_sweeps(str(mine))
    assert proc.returncode == 2 and "exists already; pass --force" in proc.stderr
    assert mine.read_text() == "my own sweep\n"
    proc = run_sweeps(str(mine), "--force")
    assert proc.returncode == 0 and mine.read_text().startswith(("#", "method", "program"))


def test_an_empty_wandb_mode_counts_as_unset(home, tmp_path):
    out = tmp_path / "runs"
    proc, _ = run_cli(*TINY, "--wandb", "auto", "--out", str(out), env=cli_env(home, WANDB_MODE=""))
    assert proc.returncode == 0, proc.stderr
    assert "WANDB_MODE" not in proc.stderr and "Traceback" not in proc.stderr
    folder = the_folder(out)
    assert_complete(folder)
    assert summary_of(folder)["wandb_mode"] == "offline"  # no key: what auto does with it unset
