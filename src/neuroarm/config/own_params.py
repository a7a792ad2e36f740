"""The parameters only a run's config has, each declared once (:class:`~neuroarm.checks.Param`):
the arm's identity, the adaptive term's choice, the phases' learning rates, the seeds,
where runs go, checkpoints, records and guards. Every other key is declared with the
object that takes it; :mod:`neuroarm.config.schema` makes the fields of both.
"""

from __future__ import annotations

import numba

from neuroarm.adaptation.network_params import PARAMS as NETWORK
from neuroarm.checks import REQUIRED, Param, Rule, integer_at_least, integer_in, one_of, optional
from neuroarm.plant.loads import LOAD_NAME

PROGRESS_MODES = ("auto", "bar", "off")
PROFILES = ("paper", "quick")
ON_DIVERGENCE = ("stop", "reset")
ADAPTIVE_TERMS = ("network", "integral", "none")  # conf/adaptation/: default, integral, none
MAX_THREADS = numba.config.NUMBA_NUM_THREADS
SEED_MAX = 2**32 - 1  # numpy's SeedSequence and nengo take seeds up to this
SEED = integer_in(0, SEED_MAX)

# the keys only a run's config has, each declared once here (every other key is declared
# with the object that takes it)
OWN = {
    "arm.name": Param(REQUIRED, None, "the arm's name, in its runs' names"),
    "arm.model": Param(REQUIRED, None, "a shipped model name or a path to an MJCF file (its "
                       "content enters the run's digest)"),
    "arm.ee_body": Param(REQUIRED, None, "the end-effector body of the model"),
    "arm.home_keyframe": Param(REQUIRED, None, "the model's keyframe the arm starts at"),
    "arm.adapted_joints": Param(REQUIRED, None, "the joints the network adapts (its output "
                                "torques)"),
    "arm.torque_limits": Param(REQUIRED, None, "each joint's peak torque [N m], used only "
                               "with guards.torque_limits=true"),
    "adaptation.name": Param("network", one_of(ADAPTIVE_TERMS), "network: the paper's SNN; "
                             "integral: a classical integral term; none: PD only"),
    "adaptation.integral": Param(None, None, "the integral term's gains (adaptation=integral "
                                 "only)"),
    "adaptation.threads": Param(None, optional(integer_in(1, MAX_THREADS), "all cores"),
                                "numba threads of the fused kernel; null: all cores or 1, "
                                "whichever steps faster (1 per job in parallel sweeps)"),
    "task.name": Param(REQUIRED, None, "the protocol's name, in its runs' names"),
    "task.train_learning_rate": Param("${learning_rate}", NETWORK["learning_rate"].rule,
                                      "the training phase's learning rate"),
    "task.test_learning_rate": Param("${learning_rate}", NETWORK["learning_rate"].rule,
                                     "the test phase's learning rate (Fig 5 B: 0)"),
    "task.target_seed": Param(None, optional(SEED, "the run's seed"), "seeds the targets "
                              "alone; null: the run's seed (which seeds the network, the "
                              "schedule and every other draw)"),
    "record.trajectories.first": Param(2, integer_at_least(0), "per-step trajectories "
                                       "(trajectories/) of the first tasks of each phase"),
    "record.trajectories.last": Param(2, integer_at_least(0), "... and of its last tasks"),
    "record.plots": Param(True, None, "learning_curve.png and paths.png in the run's folder"),
    "checkpoint.every_tasks": Param(10, integer_at_least(1), "tasks between full-state "
                                    "checkpoints a killed run resumes from (and one at every "
                                    "phase boundary)"),
    "checkpoint.resume": Param(True, None, "false: a rerun of an unfinished run starts over"),
    "checkpoint.allow_code_change": Param(False, None, "true: resume under other code or "
                                          "package versions (each segment's code is recorded); "
                                          "false: such a resume is refused"),
    "divergence.on_divergence": Param("stop", one_of(ON_DIVERGENCE), "stop: end the run, "
                                      "keeping every task; reset: arm back home, go on"),
    "guards.torque_limits": Param(False, None, "true: MuJoCo's ctrlrange = ±arm.torque_limits"),
    "seed": Param(0, SEED, "seeds the network, the targets (unless task.target_seed), the "
                  "schedule and every other draw"),
    "profile": Param("paper", one_of(PROFILES), "paper: the paper's scale; quick: the reduced "
                     "grid of make reproduce-quick"),
    "experiment_name": Param("default", None, "the folder of the runs under results_root"),
    "results_root": Param("results", Rule(lambda v: isinstance(v, str) and v.strip() != "",
                                          "a non-empty path (where runs go)"),
                          "where runs go: <results_root>/<experiment_name>/<run_name>/"),
    "run_name": Param(REQUIRED, None, "the run's folder; it ends in a digest of the "
                      "run-defining config, so a changed setting never reuses a folder"),
    "force": Param(False, None, "rerun even if a complete record of this config exists"),
    "reuse": Param(True, None, "a finished run of the same config under another experiment "
                   "is reused, not rerun"),
    "allow_huge": Param(False, None, "true: start a run of more than runs.size.MAX_TASKS tasks "
                        "(refused otherwise)"),
    "progress": Param("auto", one_of(PROGRESS_MODES), "auto: a bar in a terminal, one line per "
                      "run otherwise; bar; off"),
    "load": Param("extra_gravity", LOAD_NAME, "the unmodelled load (load=): extra_gravity, its "
                  "weaker _x1 ... _x3, point_mass, none"),
}  # fmt: skip
