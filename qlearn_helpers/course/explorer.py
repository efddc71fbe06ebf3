"""An interactive explorer: widgets set the hyperparameters, every change retrains and redraws in place.

In a notebook, `explorer = Explorer()`, then `explorer.snapshot()` (the starting picture as a
plain image, which GitHub, Colab's preview and any widget version show) and `explorer.widget()`
(the live controls). The work behind each change, `retrain` and `Picture.update`, is timed
without widgets by benchmarks/explorer.py.
"""

from __future__ import annotations

import html
import io
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from PIL import Image

from ..algorithms import ALGORITHMS, check_algorithm
from ..config import Config
from ..errors import QLearnError, check_range
from ..transitions import grid_shape, transition_table
from ..worlds import WORLDS, make_env
from .experiments import evaluate_runs
from .many_runs import ManyResult, train_many
from .plots import ARROWS, cell_roles, moving_average

if TYPE_CHECKING:  # imported only where a notebook needs them
    import IPython.display
    import ipywidgets

MAX_SLIDER_EPISODES = 5_000
"""Top of the episode slider: every world's tuned count fits."""
MAX_RUNS = 20
"""Top of the runs slider."""
TRAINING_SECONDS = 1.0
"""The training budget of one change: beyond it the runs stop early, all after the same episode, and
the status line says how many episodes fitted (20 runs x 5,000 random-walk episodes would take minutes)."""


@dataclass(frozen=True)
class Settings:
    """What the explorer's controls set: a world, an algorithm, a number of runs and their Config."""

    world: str = "CliffWalking"
    """A name in WORLDS."""
    algorithm: str = "q_learning"
    """A name in ALGORITHMS."""
    runs: int = 5
    """Independent runs trained side by side, each with its own random generator."""
    config: Config | None = None
    """What every run trains with; None: the world's tuned Config, at most MAX_SLIDER_EPISODES episodes."""

    def __post_init__(self):
        if self.world not in WORLDS:
            raise QLearnError(f"world must be one of {', '.join(WORLDS)}; got {self.world!r}")
        check_algorithm(self.algorithm)
        object.__setattr__(self, "runs", check_range("runs", self.runs, 1, MAX_RUNS, integer=True))
        tuned = WORLDS[self.world].config
        if self.config is None:
            episodes = min(tuned.n_training_episodes, MAX_SLIDER_EPISODES)
            object.__setattr__(self, "config", tuned.replace(n_training_episodes=episodes))
        elif self.config.env_id != tuned.env_id:
            raise QLearnError(f"config.env_id must be {tuned.env_id!r} for world {self.world!r}, "
                              f"got {self.config.env_id!r}")


def retrain(settings: Settings, seconds: float | None = None) -> tuple[ManyResult, dict]:
    """Train settings.runs runs and evaluate each greedily: (ManyResult, evaluate_runs summary).

    seconds: a time budget for the training (train_many's); the result then holds only the
    episodes that fitted, the same number for every run. Default None: every episode.
    """
    world, config = WORLDS[settings.world], settings.config
    result = train_many(world.env_id, config, settings.runs, algorithm=settings.algorithm,
                        seconds=seconds, **world.env_kwargs)
    summary = evaluate_runs(world.env_id, result.Qtables, config.n_eval_episodes, config.max_steps,
                            seed=config.seed + 1, **world.env_kwargs)
    return result, summary


def smoothing(episodes: int) -> int:
    """Moving-average window of the learning curve: about 4 % of the episodes, 1 to 20."""
    return max(1, min(20, episodes // 25))


class Picture:
    """One world's learning curve and mean Q-table, drawn once and then updated in place.

    Text is what costs most to draw, so the picture keeps a drawn background and only
    draws the artists that move over it: the curve and its band, the heatmap with its
    arrows and marks. The background is built in layers, each drawn again only when
    what it shows changes: the figure's fixed parts; the curve panel's axes, title and
    ticks (algorithm, numbers of episodes and runs); the colour bar, whose range is
    rounded out to round numbers, so that it rarely moves (and a colour keeps its value
    from one change to the next).
    """

    def __init__(self, world: str):
        self.world = WORLDS[world]
        env = make_env(self.world.env_id, **self.world.env_kwargs)
        self.shape = grid_shape(env)
        self.figure = Figure(figsize=(13, 4.2), dpi=80)
        self.canvas = FigureCanvasAgg(self.figure)
        self.curve, self.grid = self.figure.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.4]})
        self.figure.subplots_adjust(left=0.06, right=0.98, bottom=0.2, top=0.92, wspace=0.12)
        # The curve and its band lie above everything else in their panel, so drawing them
        # last over the background gives what a full draw gives.
        self.line, = self.curve.plot([0, 1], [0, 0], color="C0", label="mean over the runs", zorder=3)
        self.band = self.curve.fill_between([0, 1], [0, 0], [0, 0], color="C0", alpha=0.25,
                                            label="middle half of the runs (25-75 %)", zorder=2.9)
        self.curve.set(xlabel="episode", ylabel="sum of rewards in the episode")
        self.curve.grid(alpha=0.3)
        self.curve.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncols=2, frameon=False)
        cmap = colormaps["viridis"].with_extremes(bad="lightgrey")
        if self.shape is None:  # e.g. Taxi: no map, so the whole table, one column per state
            self.image = self.grid.imshow(np.zeros((env.action_space.n, env.observation_space.n)),
                                          cmap=cmap, aspect="auto", interpolation="nearest")
            self.grid.set(title="Q-table averaged over the runs (these states are not grid cells)",
                          xlabel="state", ylabel="action")
            self.marks, self.arrows, label = [], None, "Q"
        else:
            self._draw_map(env, cmap)
            label = "max Q"
        env.close()
        self.grid.tick_params(length=0)  # tick marks would poke into the heatmap drawn over them
        self.note = self.grid.text(0.5, -0.25, "", transform=self.grid.transAxes, ha="center", va="top")
        self.colorbar = self.figure.colorbar(self.image, ax=self.grid, shrink=0.8, label=label)
        arrows = [] if self.arrows is None else [self.arrows]
        self.moving = [self.band, self.line, self.image, *arrows, *self.marks,
                       *self.grid.spines.values(), self.note]  # in drawing order
        for artist in [self.curve, self.colorbar.ax, *self.moving]:
            artist.set_animated(True)  # canvas.draw() leaves them out
        self.canvas.draw()
        self.blank = self.canvas.copy_from_bbox(self.figure.bbox)  # the fixed parts only
        self.layout = self.colour_range = self.under_colour_bar = self.background = None

    def _draw_map(self, env, cmap):
        """The grid panel's artists: heatmap, G and H marks, one arrow per cell the agent stands on."""
        roles = cell_roles(transition_table(env))
        self.stand = roles == "stand"
        self.image = self.grid.imshow(np.ma.masked_all(self.shape), cmap=cmap)
        self.marks = []
        for s in np.flatnonzero(np.isin(roles, ("goal", "end"))):
            row, col = divmod(int(s), self.shape[1])
            self.marks.append(self.grid.text(col, row, "G" if roles[s] == "goal" else "H",
                                             ha="center", va="center", fontsize=12, weight="bold"))
        self.directions = np.array(ARROWS[type(env.unwrapped).__name__], dtype=float)
        rows, cols = np.divmod(np.flatnonzero(self.stand), self.shape[1])
        # One quiver for every cell; a cell without a preferred action gets a NaN (undrawn) arrow.
        self.arrows = self.grid.quiver(cols, rows, np.ones(len(rows)), np.zeros(len(rows)),
                                       angles="xy", scale_units="xy", scale=1 / 0.7, pivot="middle",
                                       color="white", width=0.006)
        self.grid.set(title="Q-table averaged over the runs: max Q and greedy action",
                      xticks=range(self.shape[1]), yticks=range(self.shape[0]), xlabel="column",
                      ylabel="row")

    def update(self, settings: Settings, result: ManyResult) -> bytes:
        """Show result (trained with settings) and return the picture as PNG bytes."""
        returns = np.asarray(result.episode_returns, dtype=float)
        runs, episodes = returns.shape
        smooth = smoothing(episodes)
        smoothed = np.array([moving_average(run, smooth) for run in returns])
        x = np.arange(smoothed.shape[1]) + smooth
        low, high = np.percentile(smoothed, [25, 75], axis=0)
        mean = smoothed.mean(axis=0)
        self.line.set_data(x, mean)
        self.band.set_verts([np.column_stack([np.r_[x, x[::-1]], np.r_[low, high[::-1]]])])
        self._show_table(result.Qtables.mean(axis=0))

        layout = (settings.algorithm, episodes, runs, self.reward_range(mean))
        if layout != self.layout:
            self.curve.set(xlim=(0, episodes), ylim=layout[-1])
            self.curve.set_title(f"{settings.algorithm}, {runs} runs: reward per episode "
                                 f"(moving average of {smooth})")
            self.canvas.restore_region(self.blank)
            self.figure.draw_artist(self.curve)  # its frame, ticks and labels, without the curve
            self.under_colour_bar = self.canvas.copy_from_bbox(self.figure.bbox)
            self.layout, self.colour_range = layout, None
        if self.image.get_clim() != self.colour_range:
            self.canvas.restore_region(self.under_colour_bar)
            self.figure.draw_artist(self.colorbar.ax)
            self.background = self.canvas.copy_from_bbox(self.figure.bbox)
            self.colour_range = self.image.get_clim()
        self.canvas.restore_region(self.background)
        for artist in self.moving:
            self.figure.draw_artist(artist)
        buffer = io.BytesIO()
        Image.fromarray(np.asarray(self.canvas.buffer_rgba())[..., :3]).save(
            buffer, format="png", compress_level=1)  # light compression: a fast encode, ~60 kB
        return buffer.getvalue()

    def reward_range(self, mean: np.ndarray) -> tuple[float, float]:
        """The world's reward range, stretched down to show the last fifth of the mean curve."""
        low, high = self.world.reward_range
        tail = float(mean[-max(1, len(mean) // 5):].min())
        if tail < low:  # e.g. a pessimistic start: the curve would be off the panel
            low = float(MaxNLocator(5).tick_values(tail, high)[0])
        return low, high

    def _show_table(self, Q):
        """Heatmap data, colour range and arrows of the mean table Q."""
        if self.arrows is None:
            values, shown = Q.T, Q
        else:
            best = Q.max(axis=1)
            values, shown = np.ma.masked_array(best, mask=~self.stand).reshape(self.shape), best[self.stand]
            # Differences of rounding size (after gamma 1, say) are ties too, not a preference.
            preferred = ~np.isclose(best, Q.min(axis=1), rtol=1e-9, atol=1e-12)[self.stand]
            dx, dy = self.directions[Q[self.stand].argmax(axis=1)].T
            self.arrows.set_UVC(np.where(preferred, dx, np.nan), np.where(preferred, -dy, np.nan))
            self.note.set_text("" if preferred.all() else
                               "no arrow: the actions of that cell are tied (all the same value)")
        low, high = float(np.min(shown)), float(np.max(shown))
        if np.isclose(low, high, rtol=1e-9, atol=1e-12):  # one value: any range shows its colour
            low, high = low - 0.5, high + 0.5
        ticks = MaxNLocator(6).tick_values(low, high)
        self.image.set_data(values)
        self.image.set_clim(float(ticks[0]), float(ticks[-1]))


def draw(settings: Settings, result: ManyResult) -> bytes:
    """The explorer's picture of result as PNG bytes, drawn on a new figure."""
    return Picture(settings.world).update(settings, result)


CONFIG_CONTROLS = ("learning_rate", "discount_factor", "max_epsilon", "min_epsilon", "decay_rate",
                   "initial_value", "n_training_episodes")
"""Config fields the explorer has a control for; the others keep the world's value."""


class Explorer:
    """The controls, the picture and the evaluation line, wired together.

    Explorer(world, algorithm, runs, **changes) starts from the world's tuned Config with
    `changes` (Config fields) applied; a value outside its control's range is refused.
    Choosing another world loads that world's tuned Config. Each change trains for at most
    about TRAINING_SECONDS; a value a control cannot take (a NaN set from code, say) is refused
    on the status line once, and the controls go back to the last settings that trained.
    """

    def __init__(self, world: str = "CliffWalking", algorithm: str = "q_learning", runs: int = 5,
                 **changes: object):
        import ipywidgets as w

        start = Settings(world, algorithm, runs)
        s = Settings(world, algorithm, runs, start.config.replace(**changes))
        look = {"style": {"description_width": "110px"}}
        slider = {"continuous_update": False, **look}  # retrain when a slider is let go
        self.controls = {
            "world": w.Dropdown(options=list(WORLDS), value=s.world, description="world", **look),
            "algorithm": w.Dropdown(options=list(ALGORITHMS), value=s.algorithm,
                                    description="algorithm", **look),
            "learning_rate": w.FloatSlider(min=0.05, max=1.0, step=0.05, description="alpha", **slider),
            "discount_factor": w.FloatSlider(min=0.5, max=1.0, step=0.01, description="gamma",
                                             **slider),
            "max_epsilon": w.FloatSlider(min=0.0, max=1.0, step=0.01, description="epsilon start",
                                         **slider),
            "min_epsilon": w.FloatSlider(min=0.0, max=1.0, step=0.01, description="epsilon floor",
                                         **slider),
            "decay": w.Checkbox(value=True, description="decay epsilon"),
            "decay_rate": w.FloatLogSlider(base=10, min=-4, max=-1, step=0.1, description="decay rate",
                                           **slider),
            "initial_value": w.FloatSlider(min=-100.0, max=20.0, step=0.5, description="initial Q",
                                           **slider),
            "n_training_episodes": w.IntSlider(min=50, max=MAX_SLIDER_EPISODES, step=50,
                                               description="episodes", **slider),
            "runs": w.IntSlider(value=s.runs, min=1, max=MAX_RUNS, description="runs (seeds)",
                                **slider),
        }
        for name, value in changes.items():
            if name in self.controls and not (name == "decay_rate" and value == 0):
                control = self.controls[name]
                low, high = control.min, control.max
                if name == "decay_rate":
                    low, high = control.base ** low, control.base ** high
                check_range(name, value, low, high)  # a slider would silently clip it
        self.picture = w.Image(format="png")
        self.status = w.HTML()
        self.pictures: dict[str, Picture] = {}
        self.base = s.config  # where the fields without a control come from
        self.current = s  # the last settings that trained: a refused value goes back to them
        self.holding = True
        self.show_config(s.config)
        for name, control in self.controls.items():
            control.observe(self.world_changed if name == "world" else self.update, names="value")
        self.holding = False
        self.update()

    def show_config(self, config: Config) -> None:
        """Set the Config controls to config's values (the caller holds back retraining)."""
        for name in CONFIG_CONTROLS:
            value = getattr(config, name)
            if name == "decay_rate":
                self.controls["decay"].value = value > 0
                value = max(value, self.controls[name].base ** self.controls[name].min)
            self.controls[name].value = value

    def world_changed(self, change: dict) -> None:
        """A new world starts from its own tuned Config: set every control, then retrain once."""
        if self.holding:  # restore() sets the world back: nothing to load
            return
        self.holding = True
        try:
            self.base = Settings(change["new"]).config
            self.show_config(self.base)
        finally:
            self.holding = False
        self.update()

    def settings(self) -> Settings:
        """What the controls say now (epsilon bounds put in order)."""
        c = self.controls
        changes = {name: c[name].value for name in CONFIG_CONTROLS}
        changes["min_epsilon"], changes["max_epsilon"] = sorted((c["min_epsilon"].value,
                                                                 c["max_epsilon"].value))
        if not c["decay"].value:
            changes["decay_rate"] = 0.0
        return Settings(c["world"].value, c["algorithm"].value, c["runs"].value,
                        self.base.replace(**changes))

    def update(self, change: dict | None = None) -> None:
        """Retrain with the current settings and show the new picture and evaluation."""
        if self.holding:
            return
        try:
            settings = self.settings()
        except QLearnError as err:  # refused once; the controls go back, so the next change works
            self.restore(self.current)
            self.status.value = (f"<b>refused</b>: {html.escape(str(err))} — the controls are back at "
                                 "the last settings that trained")
            return
        started = time.perf_counter()
        result, summary = retrain(settings, seconds=TRAINING_SECONDS)
        trained = time.perf_counter()
        self.current = settings
        if settings.world not in self.pictures:
            self.pictures[settings.world] = Picture(settings.world)
        png = self.pictures[settings.world].update(settings, result)
        drawn = time.perf_counter()
        low, high = summary["ci95"]
        episodes, asked = result.episode_returns.shape[1], settings.config.n_training_episodes
        budget = (f"retrained in {(trained - started) * 1000:.0f} ms (budget {TRAINING_SECONDS:g} s)"
                  if episodes == asked else
                  f"<b>trained {episodes:,} of {asked:,} episodes per run</b>: that is what fits the "
                  f"{TRAINING_SECONDS:g} s budget of a change (fewer runs leave more episodes each)")
        # The line goes first, so that it is in place when the new picture arrives.
        self.status.value = (
            f"<b>greedy evaluation</b>: {summary['mean']:.3f} ± {summary['std']:.3f} per episode "
            f"({summary['runs']} runs × {summary['episodes_per_run']} episodes; 95% CI of the mean "
            f"[{low:.3f}, {high:.3f}]) — {budget}, drawn in {(drawn - trained) * 1000:.0f} ms")
        self.picture.value = png

    def restore(self, settings: Settings) -> None:
        """Set every control to settings' values without retraining."""
        self.holding = True
        try:
            self.controls["world"].value = settings.world
            self.controls["algorithm"].value = settings.algorithm
            self.controls["runs"].value = settings.runs
            self.show_config(settings.config)
        finally:
            self.holding = False

    def snapshot(self) -> IPython.display.Image:
        """The current picture as a plain image, for outputs that must show without widgets."""
        from IPython.display import Image as PNG

        return PNG(data=bytes(self.picture.value), format="png")

    def widget(self) -> ipywidgets.VBox:
        """The whole explorer as one widget, ready to display."""
        import ipywidgets as w

        c = self.controls
        left = w.VBox([c["world"], c["algorithm"], c["learning_rate"], c["discount_factor"]])
        middle = w.VBox([c["max_epsilon"], c["min_epsilon"], c["decay"], c["decay_rate"]])
        right = w.VBox([c["initial_value"], c["n_training_episodes"], c["runs"]])
        return w.VBox([w.HBox([left, middle, right]), self.status, self.picture])
