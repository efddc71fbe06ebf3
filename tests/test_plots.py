import numpy as np
import pytest

from qlearn_helpers import Config, make_env, train, transition_table
from qlearn_helpers.env import find_env_id, grid_shape
from qlearn_helpers.plots import cell_roles, moving_average, plot_q_table, training_figures


def test_moving_average_by_hand():
    np.testing.assert_allclose(moving_average([1, 2, 3, 4, 5], 2), [1.5, 2.5, 3.5, 4.5])
    np.testing.assert_allclose(moving_average([1, 2, 3], 500), [2.0])  # window shrinks to fit
    assert moving_average([], 10).size == 0


def test_cell_roles_of_the_cliff_and_the_lake():
    cliff = cell_roles(transition_table(make_env("CliffWalking-v1")))
    assert (cliff == "stand").sum() == 37 and (cliff == "never").sum() == 10 and cliff[47] == "goal"
    lake = cell_roles(transition_table(make_env("FrozenLake-v1")))
    assert [i for i, r in enumerate(lake) if r == "end"] == [5, 7, 11, 12] and lake[15] == "goal"


def test_training_figures_are_the_three_panels_with_their_window():
    result = train(make_env(), Config(n_training_episodes=40), progress=False)
    figures = training_figures(result, window=500)
    assert list(figures) == ["episode_reward", "episode_length", "training_error"]
    titles = [fig.axes[0].get_title() for fig in figures.values()]
    assert "window 40" in titles[0] and "window 500" in titles[2]  # 40 episodes, many more steps
    line = figures["episode_reward"].axes[0].lines[0]
    assert line.get_ydata()[0] == pytest.approx(result.episode_returns.mean())


def arrows_of(ax):
    from matplotlib.quiver import Quiver

    return [c for c in ax.collections if isinstance(c, Quiver)]


def test_q_table_plot_draws_an_arrow_per_learned_cell_and_refuses_taxi():
    import matplotlib.pyplot as plt

    env = make_env()
    q = np.zeros((48, 4))
    q[36, 0] = q[24, 1] = 1.0
    ax = plot_q_table(q, env)
    [quiver] = arrows_of(ax)
    assert quiver.N == 2
    plt.close("all")
    with pytest.raises(ValueError, match="not grid cells"):
        plot_q_table(np.zeros((500, 6)), make_env(find_env_id("Taxi")))


def test_arrows_follow_each_worlds_own_action_numbers():
    import matplotlib.pyplot as plt

    for env_id, kwargs in [("CliffWalking-v1", {}), ("FrozenLake-v1", {"is_slippery": False})]:
        env = make_env(env_id, **kwargs)
        t = transition_table(env)
        q = np.zeros((env.observation_space.n, 4))
        state = 13 if env_id.startswith("Cliff") else 6  # a cell with room on every side
        for action in range(4):
            q[state] = 0
            q[state, action] = 1
            ax = plot_q_table(q, env)
            [quiver] = arrows_of(ax)
            dx, dy = float(quiver.U[0]), float(quiver.V[0])  # in data units: rows grow downwards
            cols = grid_shape(env)[1]
            row, col = divmod(int(t.next_state[state, action, 0]), cols)
            srow, scol = divmod(state, cols)
            # the arrow points where the move really goes (image rows grow downwards)
            assert np.sign(dx) == np.sign(col - scol) and np.sign(dy) == np.sign(row - srow)
            plt.close("all")
