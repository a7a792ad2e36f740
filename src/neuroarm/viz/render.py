"""Rollout videos of stored tasks, replayed from their joint trajectories (no simulation).

For each stored task (``trajectories/``) every ``stride``-th step is drawn with MuJoCo's
offscreen renderer: the arm at the stored joint angles, the target sphere red until the
end-effector is within the run's threshold and green from then on, and a text line with
phase, task, step and distance. Frames go to an MP4 (imageio-ffmpeg) and a GIF.

Headless machines need an offscreen OpenGL: neuroarm selects EGL (``MUJOCO_GL=egl``)
when no display is set; ``MUJOCO_GL=osmesa`` works too where libOSMesa is installed.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import imageio.v2 as imageio
import mujoco
import numpy as np
from omegaconf import OmegaConf
from PIL import Image, ImageDraw

from neuroarm.plant.arm import Arm
from neuroarm.recording.records import CONFIG_FILE
from neuroarm.recording.trajectories import load as load_trajectories

RED = (0.95, 0.1, 0.1, 1.0)
GREEN = (0.1, 0.85, 0.1, 1.0)


class RenderError(RuntimeError):
    """Rendering cannot start; the message is one line saying why and what to do."""


def _renderer(model: mujoco.MjModel, width: int, height: int) -> mujoco.Renderer:
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    try:
        return mujoco.Renderer(model, height, width)
    except Exception as error:  # any GL backend failure ends up here
        raise RenderError(
            f"no OpenGL backend for offscreen rendering (MUJOCO_GL="
            f"{os.environ.get('MUJOCO_GL', 'unset')}): {error}. Install Debian's libegl1 "
            "and libegl-mesa0 (EGL) or libosmesa6 with MUJOCO_GL=osmesa, and import "
            "neuroarm (or set MUJOCO_GL) before mujoco"
        ) from error


def _camera() -> mujoco.MjvCamera:
    camera = mujoco.MjvCamera()
    camera.lookat[:] = (0.1, 0.25, 0.45)
    camera.distance = 1.7
    camera.azimuth = -45.0
    camera.elevation = -20.0
    return camera


def render_frames(
    run_dir: Path,
    tasks: Iterable[tuple[str, int]] | None = None,
    stride: int = 20,
    width: int = 640,
    height: int = 480,
) -> list[np.ndarray]:
    """RGB frames of the chosen stored tasks (all stored ones if ``tasks`` is None)."""
    run_dir = Path(run_dir)
    cfg = OmegaConf.load(run_dir / CONFIG_FILE)
    stored = load_trajectories(run_dir)
    if not stored:
        raise RenderError(f"{run_dir} has no stored trajectories (record.trajectories)")
    chosen = sorted(stored) if tasks is None else list(tasks)
    missing = [t for t in chosen if t not in stored]
    if missing:
        raise RenderError(f"tasks {missing} are not stored in {run_dir}; stored: {sorted(stored)}")
    arm = Arm.load(cfg.arm.model, cfg.arm.ee_body, cfg.arm.home_keyframe)
    target_geom = arm.model.body("target").geomadr[0]
    renderer = _renderer(arm.model, width, height)
    camera = _camera()
    joints = [f"q{j}" for j in range(arm.n_joints)]
    frames = []
    for phase, task in chosen:
        frame = stored[(phase, task)]
        steps = [*range(0, len(frame), stride), len(frame) - 1]
        reached_by = np.flatnonzero(frame.distance.to_numpy() < cfg.task.threshold)
        first_reached = reached_by[0] if len(reached_by) else len(frame)
        for index in sorted(set(steps)):
            row = frame.iloc[index]
            arm.data.qpos[:] = row[joints].to_numpy(float)
            arm.data.mocap_pos[0] = row[["target_x", "target_y", "target_z"]].to_numpy(float)
            arm.model.geom_rgba[target_geom] = GREEN if index >= first_reached else RED
            mujoco.mj_forward(arm.model, arm.data)
            renderer.update_scene(arm.data, camera)
            image = Image.fromarray(renderer.render())
            ImageDraw.Draw(image).text(
                (10, 10),
                f"{phase} task {task}  step {int(row.step)}  "
                f"distance {100 * float(row.distance):.1f} cm",
                fill=(255, 255, 255),
                stroke_width=2,
                stroke_fill=(0, 0, 0),
            )
            frames.append(np.asarray(image))
    renderer.close()
    return frames


def render_video(
    run_dir: Path,
    tasks: Iterable[tuple[str, int]] | None = None,
    out: Path | None = None,
    stride: int = 20,
    fps: int = 50,
) -> list[Path]:
    """MP4 and GIF of the chosen stored tasks; returns the two paths.

    stride 20 at 50 frames/s plays 1 ms steps in real time.
    """
    frames = render_frames(run_dir, tasks, stride)
    out = Path(out) if out is not None else Path(run_dir) / "rollout"
    mp4, gif = out.with_suffix(".mp4"), out.with_suffix(".gif")
    with imageio.get_writer(mp4, fps=fps, codec="libx264", macro_block_size=16) as writer:
        for frame in frames:
            writer.append_data(frame)
    small = [np.asarray(Image.fromarray(f).resize((320, 240))) for f in frames[::2]]
    imageio.mimsave(gif, small, duration=2 * 1000 / fps, loop=0)
    return [mp4, gif]
