"""Weights & Biases tracking behind one switch: online with a key, offline without, or off.

Nothing here ever prompts for a key or waits for a server for long. `auto` goes
online only when a key is already configured (WANDB_API_KEY, `wandb login`'s
~/.netrc or, on Colab, a secret named WANDB_API_KEY in the Secrets panel) and the
server answers within PROBE_SECONDS; otherwise it runs offline, and `wandb sync`
uploads the run later. `plan` finds every problem that can be found before
training; `start_run` keeps W&B's caches, staging area and logs in the run's folder.
"""

from __future__ import annotations

import base64
import configparser
import json
import math
import netrc
import os
import re
import shlex
import stat
import sys
import tempfile
import urllib.error
import urllib.request
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import urlparse

import numpy as np

from ..errors import QLearnError
from ..timeouts import within

if TYPE_CHECKING:  # wandb and matplotlib are slow to import; training imports gymnasium
    from matplotlib.figure import Figure
    from wandb.sdk.wandb_run import Run

    from ..config import Config
    from ..training import TrainingResult

MODES = ("auto", "online", "offline", "disabled")
WANDB_MODES = {"online": "online", "offline": "offline", "disabled": "disabled", "dryrun": "offline",
               "run": "online"}
"""Values of the WANDB_MODE variable we accept, and what each means here."""
DEFAULT_BASE_URL = "https://api.wandb.ai"
PROBE_SECONDS = 5.0
"""Longest wait for the W&B server to answer before `auto` goes offline."""
COLAB_SECONDS = 20.0
"""Longest wait for Colab's Secrets panel (the learner may have to grant access first)."""
MAX_LOGGED_POINTS = 5_000
"""Most scalar points logged per metric; longer runs log means over blocks of episodes."""
MAX_TABLE_ROWS = 10_000
"""Most rows of a W&B table (W&B keeps no more); the whole Q-table goes in an artifact file."""
MAX_KEY_LENGTH = 4_096
"""Longest API key accepted (W&B's keys have 40 to about 90 characters, its tokens a few hundred)."""
MAX_SETTINGS_BYTES = 1_000_000
"""Largest ~/.netrc or W&B settings file read: a real one has a few lines."""


@dataclass(frozen=True)
class Plan:
    """How a run will be tracked: mode is online, offline or disabled; note is one line for the user."""

    mode: str
    note: str | None = None


def read_settings_file(path: str | os.PathLike[str], seconds: float | None = None) -> str | None:
    """The text of a small settings file, read within seconds (default PROBE_SECONDS); None if there is none.

    OSError when it cannot be read: not a regular file (NETRC=/dev/zero would be read for
    ever), larger than MAX_SETTINGS_BYTES, or no answer within seconds (a FIFO, a hung disk).
    """
    def read():
        try:
            file = open(path, "rb")  # opening a FIFO waits for a writer: inside the time bound
        except FileNotFoundError:
            return None
        with file:
            mode, size = os.fstat(file.fileno())[stat.ST_MODE], os.fstat(file.fileno()).st_size
            if not stat.S_ISREG(mode):
                raise OSError(f"{path} is not a regular file")
            if size > MAX_SETTINGS_BYTES:
                raise OSError(f"{path} has {size:,} bytes, more than a settings file holds")
            return file.read(MAX_SETTINGS_BYTES).decode("utf-8", errors="replace")

    seconds = PROBE_SECONDS if seconds is None else seconds
    try:
        return within(seconds, read)
    except TimeoutError:
        raise OSError(f"{path} could not be read within {seconds:g} s") from None


def base_url() -> str:
    """The W&B server address: WANDB_BASE_URL, else the one `wandb login --host` saved, else W&B's cloud."""
    if os.environ.get("WANDB_BASE_URL"):
        return os.environ["WANDB_BASE_URL"].rstrip("/")
    settings = configparser.ConfigParser()
    config_dir = os.environ.get("WANDB_CONFIG_DIR") or Path.home() / ".config" / "wandb"
    try:
        settings.read_string(read_settings_file(Path(config_dir) / "settings") or "")
        return settings.get("default", "base_url", fallback=DEFAULT_BASE_URL).rstrip("/")
    except (OSError, configparser.Error):
        return DEFAULT_BASE_URL


def colab_secret() -> tuple[str | None, str | None]:
    """(key, problem): the WANDB_API_KEY secret of Colab's Secrets panel; (None, None) outside Colab."""
    try:
        from google.colab import userdata
    except ImportError:
        return None, None
    try:  # bounded: an old Colab waits for the answer without a timeout
        key = within(COLAB_SECONDS, lambda: userdata.get("WANDB_API_KEY"))
    except Exception as err:  # SecretNotFoundError, NotebookAccessError, TimeoutException, ...
        if type(err).__name__ == "SecretNotFoundError":
            return None, "there is no Colab secret WANDB_API_KEY (add one in the Secrets panel, the key icon)"
        return None, (f"the Colab secret WANDB_API_KEY cannot be read ({type(err).__name__}: {err}); "
                      "turn on its 'Notebook access' in the Secrets panel")
    return (key, None) if key else (None, "the Colab secret WANDB_API_KEY is empty")


def configured_key() -> tuple[str | None, str | None, str | None]:
    """(key, where it came from, problem): WANDB_API_KEY, ~/.netrc, or Colab's Secrets."""
    if os.environ.get("WANDB_API_KEY"):
        return os.environ["WANDB_API_KEY"], "WANDB_API_KEY", None
    key, netrc_problem = netrc_key(urlparse(base_url()).hostname)
    if key:
        return key, "~/.netrc", None
    key, problem = colab_secret()
    if key:
        os.environ["WANDB_API_KEY"] = key  # so that wandb finds it too, instead of prompting
        return key, "the Colab secret WANDB_API_KEY", None
    return None, None, problem or netrc_problem


def netrc_key(host: str | None) -> tuple[str | None, str | None]:
    """(key, problem): the password ~/.netrc (or $NETRC) holds for host, read within PROBE_SECONDS."""
    path = os.environ.get("NETRC") or os.path.join(os.path.expanduser("~"), ".netrc")
    try:
        if read_settings_file(path) is None:
            return None, None
        # The file is small and regular: netrc reads it again itself, still within the bound.
        entry = within(PROBE_SECONDS, lambda: netrc.netrc(path).authenticators(host))
    except (OSError, TimeoutError, netrc.NetrcParseError) as err:
        return None, f"the netrc file cannot be used ({err})"
    return (entry[2], None) if entry and entry[2] else (None, None)


def key_problem(key: str) -> str | None:
    """Why key cannot be a W&B API key, or None: 40+ ASCII letters, digits or _ (a prefix- allowed)."""
    if len(key) > MAX_KEY_LENGTH:
        return f"it has {len(key):,} characters, W&B keys have at most {MAX_KEY_LENGTH:,}"
    if re.fullmatch(r"[\w-]+\.[\w-]+\.[\w-]+", key, flags=re.ASCII):  # a JSON web token: W&B takes those too
        return None
    secret = key.split("-", 1)[-1]
    if not re.fullmatch(r"[\w-]+", secret, flags=re.ASCII):
        return "it may only hold ASCII letters, digits, '_' and '-'"
    if len(secret) < 40:
        return f"it has {len(secret)} characters, W&B keys have 40 or more"
    return None


def probe(url: str, key: str, timeout: float = PROBE_SECONDS) -> str | None:
    """None when the W&B server at url answers within timeout and accepts key; else why not."""
    request = urllib.request.Request(
        url.rstrip("/") + "/graphql", data=json.dumps({"query": "query { viewer { id } }"}).encode(),
        headers={"Content-Type": "application/json",
                 "Authorization": "Basic " + base64.b64encode(f"api:{key}".encode()).decode()})

    def ask():
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return json.loads(response.read(1_000_000) or b"{}")

    try:  # `within` bounds the whole attempt, name lookup included (urlopen's timeout does not)
        body = within(timeout + 1, ask)
    except urllib.error.HTTPError as err:
        return (f"{url} rejected the key (HTTP {err.code})" if err.code in (401, 403)
                else f"{url} answered HTTP {err.code}")
    except (OSError, ValueError) as err:  # refused, timed out, not JSON
        return f"no answer from {url} ({getattr(err, 'reason', err)})"
    data = body.get("data") if isinstance(body, dict) else None
    viewer = data.get("viewer") if isinstance(data, dict) else None
    return None if isinstance(viewer, dict) else f"{url} did not accept the key"


def check_wandb_settings() -> None:
    """Raise QLearnError if W&B would refuse its WANDB_* variables (checked by W&B's own Settings)."""
    import wandb

    settings = wandb.Settings()
    if not hasattr(settings, "update_from_env_vars"):  # older wandb: it checks them at init
        return
    try:
        settings.update_from_env_vars(dict(os.environ))
    except Exception as err:  # pydantic's ValidationError, wandb's UsageError
        problems = [f"{'.'.join(map(str, e['loc']))}: {e['msg']}, got {e.get('input')!r}"
                    for e in getattr(err, "errors", lambda: [])()] or [str(err)]
        raise QLearnError(f"W&B refuses its WANDB_* environment variables: {'; '.join(problems)}") from None


def plan(mode: str = "auto", *, check_server: bool = True) -> Plan:
    """Decide online/offline/disabled before training, or raise QLearnError naming what to fix.

    `online` (asked for, or WANDB_MODE=online with auto) needs a well-formed key and
    a server that answers; `auto` falls back to offline with a one-line note instead.
    """
    if mode not in MODES:
        raise QLearnError(f"wandb mode must be one of {', '.join(MODES)}, got {mode!r}")
    if mode == "disabled":
        return Plan("disabled")
    if os.environ.get("WANDB_MODE") == "":  # set but empty counts as unset, for W&B's own checks too
        del os.environ["WANDB_MODE"]
    env_mode = os.environ.get("WANDB_MODE")
    if env_mode is not None and env_mode not in WANDB_MODES:
        raise QLearnError(f"WANDB_MODE must be one of {', '.join(WANDB_MODES)} (or unset), got "
                          f"{env_mode!r}")
    check_wandb_settings()
    asked_online = mode == "online"
    if mode == "auto":
        mode = WANDB_MODES[env_mode] if env_mode else "online"
        asked_online = env_mode is not None and mode == "online"
    if mode != "online":
        return Plan(mode)

    key, source, problem = configured_key()
    if key is None:
        if not asked_online:
            return Plan("offline", f"note: W&B runs offline: {problem}" if problem else None)
        raise QLearnError("wandb mode 'online' needs a key: run `wandb login` or set WANDB_API_KEY "
                          f"(or use offline and `wandb sync` later){'; ' + problem if problem else ''}")
    problem = key_problem(key)
    if problem is None and check_server:
        problem = probe(base_url(), key)
    elif problem is not None:
        problem = f"the key in {source} is malformed: {problem}"
    if problem is None:
        return Plan("online")
    if asked_online:
        raise QLearnError(f"wandb mode 'online': {problem}; use --wandb offline and `wandb sync` later")
    return Plan("offline", f"note: W&B runs offline ({problem}); upload the run later with wandb sync")


def keep_files_in(directory: str | os.PathLike[str]) -> None:
    """Point W&B's cache, artifact staging and download folders at directory/wandb.

    W&B otherwise fills ~/.cache/wandb and ~/.local/share/wandb run after run, and
    fails when HOME cannot be written. Staged files stay with the run because an
    offline run's `wandb sync` uploads them from there. These are set even when
    already set (a notebook's earlier run leaves them to its children). The config
    folder is only read during a run: it stays where the user's settings are.
    """
    root = Path(directory, "wandb").resolve()
    os.environ["WANDB_CACHE_DIR"] = str(root / "cache")
    os.environ["WANDB_DATA_DIR"] = str(root / "data")
    os.environ["WANDB_ARTIFACT_DIR"] = str(root / "artifacts")
    if not (Path.home() / ".config" / "wandb" / "settings").is_file():
        os.environ.setdefault("WANDB_CONFIG_DIR", str(root / "config"))
    root.mkdir(parents=True, exist_ok=True)


def start_run(config: Config | dict[str, Any], mode: str = "auto", *, project: str = "qlearn-course",
              directory: str | os.PathLike[str] | None = None, name: str | None = None,
              algorithm: str = "q_learning", env_options: Mapping[str, object] | None = None,
              **init: Any) -> Run:
    """wandb.init in the planned mode (a fallback note goes to stderr); returns the run.

    config is a training run's Config (recorded with its algorithm and env_options) or a
    plain dict of what to record; init goes to wandb.init as is (entity, job_type, ...).
    """
    import wandb

    decided = plan(mode)
    if decided.note:
        print(decided.note, file=sys.stderr)
    directory = Path(directory or ".")
    if decided.mode != "disabled":
        keep_files_in(directory)
    settings = {"silent": True, "console": "off", "init_timeout": 30.0, "finish_timeout": 60.0}
    known = getattr(wandb.Settings, "model_fields", settings)  # wandb 0.28 lacks some of these
    # Process-wide too: W&B prints its login line, and sends telemetry to the server (waiting for
    # it at exit) whenever its global settings say online, whatever this run's mode.
    offline = {"mode": "offline"} if decided.mode == "offline" else {}
    wandb.setup(settings=wandb.Settings(silent=True, **offline))
    if not isinstance(config, dict):
        config = {**config.to_dict(), "algorithm": algorithm, "env_options": dict(env_options or {})}
    return wandb.init(project=project, name=name, dir=str(directory), mode=decided.mode, config=config,
                      settings=wandb.Settings(**{k: v for k, v in settings.items() if k in known}), **init)


def _blocks(values, size):
    """Means over consecutive blocks of `size` values (the last block may be shorter)."""
    values = np.asarray(values, dtype=float)
    n_blocks = math.ceil(len(values) / size)
    return [float(values[i * size:(i + 1) * size].mean()) for i in range(n_blocks)]


def log_training(run: Run, result: TrainingResult, max_points: int = MAX_LOGGED_POINTS) -> None:
    """Log return, length and epsilon per episode as W&B scalars, at most max_points of each.

    Each point's x value is its episode; beyond max_points episodes a point is
    the mean of a block of episodes, and the run summary records the block size.
    """
    # An interrupted train() may have counted one episode more in one list than another.
    n = min(len(result.episode_returns), len(result.episode_lengths), len(result.epsilons))
    if n == 0:
        return
    block = math.ceil(n / max_points)
    run.define_metric("episode")
    run.define_metric("train/*", step_metric="episode")
    series = {
        "train/episode_return": _blocks(result.episode_returns[:n], block),
        "train/episode_length": _blocks(result.episode_lengths[:n], block),
        "train/epsilon": _blocks(result.epsilons[:n], block),
    }
    for i in range(len(series["train/episode_return"])):
        run.log({"episode": min((i + 1) * block, n), **{k: v[i] for k, v in series.items()}})
    run.summary["train/episodes_per_point"] = block
    run.summary["train/episodes"] = n
    run.summary["train/interrupted"] = result.interrupted


def log_results(run: Run, *, figures: Mapping[str, Figure | str | os.PathLike[str]] | None = None,
                gif_path: str | os.PathLike[str] | None = None, Qtable: np.ndarray | None = None,
                evaluation: tuple[float, float] | None = None,
                q_table_path: str | os.PathLike[str] | None = None) -> None:
    """Log figures (pyplot figures or image paths), the GIF, the Q-table and the evaluation.

    The Q-table goes to W&B whole as an artifact file, q_table.npy (q_table_path, if it is
    saved already), and is shown as a table of at most MAX_TABLE_ROWS rows: a note on
    stderr and the run's summary say when it shows only the first rows.
    """
    import wandb

    payload = {f"plots/{stem}": wandb.Image(str(fig) if isinstance(fig, (str, os.PathLike)) else fig)
               for stem, fig in (figures or {}).items()}
    if gif_path is not None:
        payload["greedy_path"] = wandb.Video(str(gif_path), format="gif")
    if Qtable is not None:
        log_q_table_file(run, Qtable, q_table_path)
        shown = Qtable[:MAX_TABLE_ROWS]
        columns = ["state"] + [f"action_{a}" for a in range(Qtable.shape[1])]
        rows = [[s, *row] for s, row in enumerate(shown.tolist())]
        payload["q_table"] = wandb.Table(columns=columns, data=rows)
        run.summary["q_table/rows"], run.summary["q_table/rows_shown"] = len(Qtable), len(shown)
        if len(shown) < len(Qtable):
            print(f"note: W&B keeps {MAX_TABLE_ROWS:,} rows of a table: the run shows the first "
                  f"{len(shown):,} of the Q-table's {len(Qtable):,} states; the whole table is its "
                  "artifact file q_table.npy", file=sys.stderr)
    if payload:
        run.log(payload)
    if evaluation is not None:
        run.summary["eval/mean_reward"], run.summary["eval/std_reward"] = evaluation


def log_q_table_file(run: Run, Qtable: np.ndarray, path: str | os.PathLike[str] | None = None) -> None:
    """Log Qtable as the artifact `q_table-<run id>` (type q-table) holding q_table.npy."""
    import wandb

    artifact = wandb.Artifact(f"q_table-{run.id}", type="q-table",
                              metadata={"shape": list(Qtable.shape), "dtype": str(Qtable.dtype)})
    if path is not None:
        artifact.add_file(str(path), name="q_table.npy")
    else:
        with tempfile.TemporaryDirectory() as folder:  # add_file copies it to W&B's staging area
            np.save(Path(folder, "q_table.npy"), Qtable)
            artifact.add_file(str(Path(folder, "q_table.npy")), name="q_table.npy")
    run.log_artifact(artifact)


def sync_command(run: Run | None) -> str | None:
    """The `wandb sync ...` command that uploads an offline run, quoted for a shell; None for other modes."""
    if run is None or not run.settings.mode.startswith("offline"):
        return None
    return f"wandb sync {shlex.quote(str(run.settings.sync_dir))}"
