"""The adapted joints' speeds on the PD-only visit, behind ``arm.input_scaling.velocity_bounds``.

python analysis/velocity_bounds.py [--seeds 0-9] [--out src/neuroarm/data/velocity_bounds.md]

For each reading (``best_fit``, ``spec``), target count (3 and 9) and seed, the OSC
without the network reaches the run's targets once in training order under the run's
load (the calibration visit of ``mode=calibrate``), and every step's |dq| of the adapted
joints is kept. The table gives, per joint, quantiles of |dq| [rad/s] pooled over all of
them, the bound its rule gives (:func:`rule_bound`) and the bound the config's
``joint_range`` mode uses beside them.
"""

import argparse
import sys
from pathlib import Path

from neuroarm.startup import interrupt_at_ctrl_c, leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

import math

import numpy as np

from neuroarm.api import compose
from neuroarm.config.arm_checks import checked_arm
from neuroarm.recording.build import controller_factory, load_of
from neuroarm.task.loop import ClosedLoop

QUANTILES = (0.5, 0.9, 0.99, 0.999, 1.0)
MARGIN, STEP = 1.5, 0.5  # the bound: 1.5 x the 0.99 quantile, rounded up to 0.5 rad/s
CONDITIONS = (("best_fit", 3), ("best_fit", 9), ("spec", 3), ("spec", 9))


def visit(reading: str, n_targets: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(steps, joints) |dq| [rad/s] of the adapted joints on one PD-only visit, and
    (joints,) how far each went past its MJCF range [rad] (0 inside it or continuous)."""
    cfg = compose(f"reading={reading}", f"n_targets={n_targets}", f"seed={seed}")
    checked = checked_arm(cfg)
    arm, joints = checked.arm.copy(), checked.joints
    # a PD-only visit measures the speeds; no divergence guard stops it
    loop = ClosedLoop(arm, controller_factory(cfg)(arm), load_of(cfg), max_joint_speed=math.inf)
    speeds: list[np.ndarray] = []
    angles: list[np.ndarray] = []

    def record(state) -> None:
        speeds.append(np.abs(state.data.qvel[joints]))
        angles.append(state.data.qpos[joints].copy())

    for target in checked.targets:
        loop.reach(target, cfg.task.max_steps, cfg.task.threshold, observe=record)
    q, limits = np.array(angles), arm.joint_limits[joints]
    past = np.maximum(limits[:, 0] - q.min(axis=0), q.max(axis=0) - limits[:, 1])
    return np.array(speeds), np.nan_to_num(np.maximum(past, 0.0))


def rule_bound(speeds: np.ndarray) -> float:
    """MARGIN x the 0.99 quantile of ``speeds`` [rad/s], rounded up to a multiple of STEP."""
    return float(STEP * np.ceil(MARGIN * np.quantile(speeds, 0.99) / STEP))


def table(speeds: np.ndarray, bounds: list[float] | None) -> str:
    head = "| joint | " + " | ".join(f"q{q:g}" for q in QUANTILES) + " | rule | config |"
    lines = [head, "|" + "---|" * (len(QUANTILES) + 3)]
    for joint, column in enumerate(speeds.T):
        values = " | ".join(f"{v:.3f}" for v in np.quantile(column, QUANTILES))
        config = "none" if bounds is None else f"{bounds[joint]:g}"
        lines.append(f"| {joint} | {values} | {rule_bound(column):g} | {config} |")
    return "\n".join(lines)


def main() -> int:
    interrupt_at_ctrl_c()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0-9", help="first-last")
    parser.add_argument("--out", type=Path, default=Path("src/neuroarm/data/velocity_bounds.md"))
    args = parser.parse_args()
    first, last = (int(v) for v in args.seeds.split("-"))
    seeds = range(first, last + 1)
    visits = [visit(r, n, s) for r, n in CONDITIONS for s in seeds]
    speeds = np.concatenate([speeds for speeds, _ in visits], axis=0)
    past = np.max([past for _, past in visits], axis=0)
    configured = compose().arm.input_scaling.velocity_bounds
    bounds = None if configured is None else list(configured)
    conditions = ", ".join(f"`{r}` at {n} targets" for r, n in CONDITIONS)
    text = (
        "## The adapted joints' speeds on the PD-only visit (generated)\n\n"
        f"`python analysis/velocity_bounds.py --seeds {args.seeds}`: |dq| [rad/s] of each "
        f"adapted joint over {len(speeds)} steps of the PD-only visit (the OSC without the "
        f"network, under the run's load, each target once) for {conditions}, seeds "
        f"{first}-{last}. Quantiles pooled over all of them; `q1` is the largest. The rule's "
        f"bound is {MARGIN:g} x the 0.99 quantile, rounded up to {STEP:g} rad/s: the PD "
        "visit is slower than a learning arm, hence the margin.\n\n"
        f"{table(speeds, bounds)}\n\n"
        "The largest excursion past a joint's MJCF range over the same visits [rad] "
        "(0 for a continuous joint): "
        + ", ".join(f"joint {j} {v:.4f}" for j, v in enumerate(past))
        + f"; the config's `range_margin` is {compose().arm.input_scaling.range_margin:g}.\n"
    )
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
