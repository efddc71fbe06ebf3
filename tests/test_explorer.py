import numpy as np

from qlearn_helpers import explorer as ex


def test_every_world_trains_and_draws(monkeypatch):
    for world, start in ex.STARTING_POINTS.items():
        settings = ex.Settings(world=world, episodes=60, seeds=2, **start)
        result, summary = ex.retrain(settings, eval_episodes=5)
        assert result.episode_returns.shape == (2, 60) and summary["runs"] == 2
        assert ex.draw(settings, result)[:8] == b"\x89PNG\r\n\x1a\n"


def test_epsilon_bounds_are_put_in_order():
    config = ex.Settings(max_epsilon=0.1, min_epsilon=0.3).config()
    assert (config.min_epsilon, config.max_epsilon) == (0.1, 0.3)


def test_a_control_change_retrains_and_redraws(monkeypatch):
    calls = []
    real = ex.retrain
    monkeypatch.setattr(ex, "retrain", lambda s, **k: calls.append(s.learning_rate) or real(s, **k))
    explorer = ex.Explorer(episodes=100, seeds=2)
    before = explorer.picture.value
    explorer.controls["learning_rate"].value = 0.9
    assert calls == [0.5, 0.9]
    assert explorer.picture.value != before and "retrained in" in explorer.status.value


def test_choosing_a_world_loads_its_starting_point_and_retrains_once(monkeypatch):
    calls = []
    real = ex.retrain
    monkeypatch.setattr(ex, "retrain", lambda s, **k: calls.append(s.world) or real(s, **k))
    explorer = ex.Explorer(episodes=100, seeds=2)
    explorer.controls["world"].value = "FrozenLake, not slippery"
    assert calls == ["CliffWalking", "FrozenLake, not slippery"]
    assert explorer.settings.learning_rate == 0.7 and explorer.settings.decay_rate == 0.0005
    assert np.isclose(explorer.controls["decay_rate"].value, 0.0005)


def test_unticking_decay_fixes_epsilon():
    explorer = ex.Explorer(episodes=50, seeds=1)
    explorer.controls["decay"].value = False
    assert explorer.settings.decay_rate == 0.0
