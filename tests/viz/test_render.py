"""Rollout rendering of a real (tiny) run, offscreen, and progress-bar rules."""

import numpy as np
import pytest

from neuroarm.recording.progress import wants_bar
from neuroarm.recording.runner import run
from neuroarm.viz.render import RenderError, render_frames, render_video


@pytest.fixture(scope="module")
def stored_run(tmp_path_factory):
    from conftest import CONF_DIR, TINY
    from hydra import compose, initialize_config_dir

    root = tmp_path_factory.mktemp("render")
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=[*TINY, f"results_root={root}"])
    return run(cfg)


def test_frames_show_the_arm_and_are_not_blank(stored_run):
    frames = render_frames(stored_run, [("train", 0)], stride=100)
    assert len(frames) >= 3
    for frame in frames:
        assert frame.shape == (480, 640, 3)
        assert frame.std() > 20, "a blank frame has no contrast"
    assert not np.array_equal(frames[0], frames[-1]), "the arm moves between frames"


def test_video_and_gif_are_written(stored_run, tmp_path):
    mp4, gif = render_video(stored_run, [("test", 1)], tmp_path / "clip", stride=100)
    assert mp4.stat().st_size > 1000 and gif.stat().st_size > 1000


def test_missing_tasks_are_named(stored_run):
    with pytest.raises(RenderError, match=r"tasks \[\('test', 99\)\] are not stored"):
        render_frames(stored_run, [("test", 99)])


@pytest.mark.parametrize(
    ("mode", "multirun", "expected"),
    [("bar", False, True), ("off", False, False), ("auto", True, False)],
)
def test_progress_bar_rules(mode, multirun, expected):
    assert wants_bar(mode, multirun) is expected


def test_auto_progress_is_off_without_a_terminal(capsys):
    assert wants_bar("auto", multirun=False) is False  # pytest captures stdout
