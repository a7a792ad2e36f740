"""The Hydra configs compose into the paper's runs, and bad values stop before simulating."""

import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT
from hydra.errors import HydraException
from omegaconf import OmegaConf
from omegaconf.errors import OmegaConfBaseException

from neuroarm.cli import describe
from neuroarm.config.validation import ConfigError, validate
from neuroarm.recording.build import build

EXPERIMENTS = {
    "fig2_ensemble_size": {"n_neurons": "2500,5000,10000"},
    "fig3_learning_rate": {"learning_rate": "1.0e-3,1.0e-5,1.0e-4,5.0e-5"},  # the paper's A-D
    "fig4_target_count": {"n_targets": "range(4,10)"},
    "fig5_training_variants": {"task": "no_learning,frozen_test,test_only,paper"},
}


def test_default_is_the_papers_run(compose_config):
    cfg = compose_config()
    assert cfg.n_neurons == 5000
    assert cfg.learning_rate == 5e-5
    assert cfg.n_targets == 3
    assert cfg.seed == 0
    assert cfg.arm.name == "jaco2" and cfg.load.name == "extra_gravity"
    assert cfg.load.factor == 4.0
    assert cfg.controller.kp == 200.0 and cfg.controller.null_kd == 10.0
    assert cfg.controller.kv is None and cfg.controller.vmax == 0.5
    assert cfg.adaptation.n_ensembles == 5 and cfg.adaptation.backend == "fused"
    task = cfg.task
    assert (task.train_cycles, task.n_test_tasks, task.max_steps) == (20, 1000, 2000)
    assert task.threshold == 0.02
    assert task.train_learning_rate == task.test_learning_rate == 5e-5
    validate(cfg)


def test_the_keys_users_rely_on_are_overridable(compose_config):
    cfg = compose_config(
        "n_neurons=123",
        "learning_rate=0.001",
        "n_targets=4",
        "seed=7",
        "arm=twolink",
        "load=point_mass",
        "adaptation.n_ensembles=1",
        "task.train_cycles=2",
        "task.n_test_tasks=3",
        "task.max_steps=100",
        "task.threshold=0.05",
    )
    assert (cfg.n_neurons, cfg.learning_rate, cfg.n_targets, cfg.seed) == (123, 1e-3, 4, 7)
    assert cfg.arm.adapted_joints == [0, 1] and cfg.load.mass_kg == 1.0
    assert cfg.task.train_learning_rate == 1e-3, "phase rates follow learning_rate"
    assert cfg.run_name.startswith("twolink_point_mass_paper_n123x1_lr0.001_t4_s7_")


@pytest.mark.parametrize(("experiment", "sweep"), EXPERIMENTS.items())
def test_each_figure_has_an_experiment_with_its_sweep(compose_config, experiment, sweep):
    cfg = compose_config(f"+experiment={experiment}", return_hydra_config=True)
    assert cfg.experiment_name == experiment
    assert dict(cfg.hydra.sweeper.params) == sweep
    assert cfg.hydra.sweep.dir == f"results/{experiment}"


def test_fig5_variants_set_the_phase_learning_rates(compose_config):
    variants = {
        name: compose_config("+experiment=fig5_training_variants", f"task={name}").task
        for name in ("no_learning", "frozen_test", "test_only", "paper")
    }
    assert (
        variants["no_learning"].train_learning_rate,
        variants["no_learning"].test_learning_rate,
    ) == (0, 0)
    assert variants["frozen_test"].train_learning_rate == 5e-5
    assert variants["frozen_test"].test_learning_rate == 0
    assert variants["test_only"].train_phase is False and variants["test_only"].n_test_tasks == 1000
    assert variants["paper"].train_cycles == 20
    assert len({v.name for v in variants.values()}) == 4, "variants land in distinct run dirs"


def test_run_directory_is_discoverable_without_timestamps(compose_config):
    cfg = compose_config(
        "+experiment=fig3_learning_rate", "learning_rate=1e-4", return_hydra_config=True
    )
    assert cfg.hydra.run.dir == "results/fig3_learning_rate/" + cfg.run_name
    assert cfg.hydra.sweep.subdir == cfg.run_name
    assert "lr0.0001" in cfg.run_name


def test_every_distinct_config_gets_its_own_run_directory(compose_config):
    default = compose_config().run_name
    assert compose_config().run_name == default
    assert compose_config("task.threshold=0.05").run_name != default
    assert compose_config("adaptation.radius=1.0").run_name != default
    assert compose_config("results_root=elsewhere", "force=true").run_name == default
    # settings that change no number of the run (tested elsewhere) keep its directory
    assert compose_config("adaptation.threads=1", "checkpoint.every_tasks=3").run_name == default
    assert compose_config("guards.training_signal_clip=5").run_name != default


def test_the_other_kd_reading_is_one_override_away(compose_config):
    assert compose_config("controller.kv=10").controller.kv == 10


# (overrides, what the one error line must say): types are Hydra's (schema), the rest ours
BAD_INPUTS = [
    (["n_neurons=0"], "n_neurons=0 is not allowed: an integer >= 1"),
    (["n_neurons=abc"], "n_neurons: Value 'abc' of type 'str' could not be converted to Integer"),
    (["n_neurons=2.5"], "n_neurons: Value '2.5' of type 'float' could not be converted"),
    (["learning_rate=-1e-5"], "learning_rate=-1e-05 is not allowed: a number >= 0"),
    (["learning_rate=fast"], "learning_rate: Value 'fast' of type 'str' could not be converted"),
    (["n_targets=0"], "n_targets=0 is not allowed: an integer >= 1"),
    (["n_targets=1"], "n_targets=1 is not allowed: a test phase needs >= 2 targets"),
    (["seed=-1"], "seed=-1 is not allowed: an integer from 0 to 4294967295"),
    (["adaptation.n_ensembles=0"], "adaptation.n_ensembles=0 is not allowed: an integer >= 1"),
    (
        ["adaptation.backend=gpu"],
        "adaptation.backend='gpu' is not allowed: one of ('nengo', 'fused')",
    ),
    (
        ["adaptation.threads=0"],
        "adaptation.threads=0 is not allowed: null (all cores) or an integer",
    ),
    (["adaptation.tau_rc=0"], "adaptation.tau_rc=0.0 is not allowed: seconds > 0"),
    (["task.threshold=0"], "task.threshold=0.0 is not allowed: metres > 0"),
    (["task.threshold=-0.01"], "task.threshold=-0.01 is not allowed: metres > 0"),
    (["task.max_steps=0"], "task.max_steps=0 is not allowed: an integer >= 1"),
    (["task.train_cycles=-1"], "task.train_cycles=-1 is not allowed: an integer >= 0"),
    (["task.test_learning_rate=-1"], "task.test_learning_rate=-1.0 is not allowed: a number >= 0"),
    (["task.train_phase=maybe"], "task.train_phase: Value 'maybe' is not a valid bool"),
    (
        ["task.train_phase=false", "task.n_test_tasks=0"],
        "task.n_test_tasks=0 is not allowed: a run needs tasks",
    ),
    (["controller.kp=0"], "controller.kp=0.0 is not allowed: a number > 0"),
    (["controller.vmax=-1"], "controller.vmax=-1.0 is not allowed: m/s > 0"),
    (["arm.input_scaling.mode=guess"], "arm.input_scaling.mode='guess' is not allowed: one of"),
    (["arm=foo"], "Could not find 'arm/foo' Available options in 'arm':"),
    (["load=anvil"], "Could not find 'load/anvil'"),
    (
        ["load.name=anvil"],
        "load='anvil' is not allowed: one of ('none', 'extra_gravity', 'point_mass')",
    ),
    (
        ["load.factor=heavy"],
        "load.factor: Value 'heavy' of type 'str' could not be converted to Float",
    ),
    (["load=point_mass", "load.factor=2"], "load.factor is not a key of this config; allowed keys"),
    (["nneurons=3"], "nneurons is not a key of this config; allowed keys here: arm, load"),
    (["+nneurons=3"], "nneurons=3 is not allowed: not a key of this config"),
    (["+arm.speed=3"], "arm.speed=3 is not allowed: not a key of this config"),
    (["profile=fast"], "profile='fast' is not allowed: one of ('paper', 'quick')"),
    (["progress=loud"], "progress='loud' is not allowed: one of ('auto', 'bar', 'off')"),
    (["checkpoint.every_tasks=0"], "checkpoint.every_tasks=0 is not allowed: an integer >= 1"),
    (["divergence.max_joint_speed=0"], "divergence.max_joint_speed=0.0 is not allowed: rad/s > 0"),
    (["divergence.on_divergence=explode"], "divergence.on_divergence='explode' is not allowed"),
    (["guards.training_signal_clip=0"], "guards.training_signal_clip=0.0 is not allowed"),
    # every float key refuses NaN and infinities where they would run silently
    (["arm.targets.z_min=nan"], "arm.targets.z_min=nan is not allowed"),
    (["arm.targets.min_separation=nan"], "arm.targets.min_separation=nan is not allowed"),
    (["arm.targets.perturbation=nan"], "arm.targets.perturbation=nan is not allowed: rad > 0"),
    (["load.factor=inf"], "load.factor=inf is not allowed: a number >= 0, finite"),
    (["load.factor=-1"], "load.factor=-1.0 is not allowed: a number >= 0"),
    (["load=point_mass", "load.mass_kg=inf"], "load.mass_kg=inf is not allowed: kg >= 0"),
    (["arm.input_scaling.n_std=inf"], "arm.input_scaling.n_std=inf is not allowed"),
    (["controller.kv=nan"], "controller.kv=nan is not allowed: null (sqrt(2 kp)) or"),
    (["adaptation.intercepts.mode=0.9"], "adaptation.intercepts: intercepts: need 0 <= left"),
    (["experiment_name=a/b"], "experiment_name='a/b' is not allowed: one directory name"),
    (["experiment_name=" + "x" * 256], "is not allowed: one directory name"),
    (["n_neurons=1000000000"], "n_neurons=1000000000 is not allowed: 5 ensembles of it need"),
]


def first_error_line(compose_config, overrides: list[str]) -> str:
    """What a user sees for ``overrides``: the one line of the first error found."""
    try:
        validate(compose_config(*overrides))
    except (ConfigError, HydraException, OmegaConfBaseException) as error:
        line = describe(error)
        assert line is not None
        return line
    raise AssertionError(f"{overrides} composed and validated without an error")


@pytest.mark.parametrize(("overrides", "message"), BAD_INPUTS, ids=lambda v: " ".join(v))
def test_bad_inputs_give_one_line_naming_key_value_and_rule(compose_config, overrides, message):
    line = first_error_line(compose_config, overrides)
    assert message in line
    assert "\n" not in line


@pytest.mark.parametrize(
    "overrides",
    [
        ["n_neurons=abc"],
        ["+nneurons=3"],
        ["learning_rate=-1"],
        ["arm=foo"],
        # a sweep is checked point by point before its first run starts
        ["-m", "n_neurons=10,0", "task.train_cycles=1", "task.n_test_tasks=2"],
        ["-m", "+experiment=fig2_ensemble_size", "arm.adapted_joints=[0,9]"],
        # a load parameter is an object's rule, checked with the others before any run
        ["-m", "+experiment=smoke", "load.factor=4,-1"],
        # composition errors of a later point: one line too, no warning about the callback
        ["-m", "+experiment=smoke", "load=none,heavy"],
        ["-m", "+experiment=smoke", "n_neurons=100,lots"],
        # the targets are drawn in the pre-check: a region that cannot hold them, or more
        # targets than draws, is refused before any run
        ["-m", "+experiment=smoke", "n_targets=3,1000000"],
        ["-m", "+experiment=smoke", "seed=0,1", "arm.targets.min_separation=3"],
    ],
    ids=" ".join,
)
def test_the_command_line_prints_one_line_and_exits_2(overrides, tmp_path):
    result = subprocess.run(
        [sys.executable, str(ROOT / "reproduce" / "run.py"), *overrides],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("neuroarm: invalid config: "), result.stderr
    assert not list(tmp_path.rglob("metadata.json")), "no run may start"


def test_guards_that_need_arm_values_are_checked_before_simulating(compose_config):
    with pytest.raises(ConfigError, match=r"arm.torque_limits=None is not allowed: 2 torques"):
        build(compose_config("n_neurons=10", "arm=twolink", "guards.torque_limits=true"))


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["arm.adapted_joints=[0,9]"], "arm.adapted_joints=[0, 9] is not allowed"),
        (["arm.input_scaling.mode=fixed"], "arm.input_scaling.means=None is not allowed: 10"),
        (
            [
                "arm.input_scaling.mode=fixed",
                "arm.input_scaling.means=[0,0]",
                "arm.input_scaling.variances=[1,1]",
            ],
            "arm.input_scaling.means=[0.0, 0.0] is not allowed: 10 numbers",
        ),
        (["arm.targets.z_min=5.0", "arm.targets.max_draws=500"], "found only 0 of 3 targets"),
        (
            [
                "arm.input_scaling.mode=fixed",
                "arm.input_scaling.means=[nan,0,0,0,0,0,0,0,0,0]",
                "arm.input_scaling.variances=[1,1,1,1,1,1,1,1,1,1]",
            ],
            "arm.input_scaling.means=[nan, 0.0, 0.0",
        ),
    ],
)
def test_arm_dependent_errors_are_found_before_simulating(compose_config, overrides, message):
    cfg = compose_config("n_neurons=10", *overrides)
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        build(cfg)


def test_resolved_config_is_plain_yaml(compose_config):
    text = OmegaConf.to_yaml(compose_config(), resolve=True)
    assert "${" not in text


@pytest.mark.parametrize("reading", ["best_fit", "spec"])
def test_the_tfww_map_keeps_the_committed_digests_and_sct_gets_new_ones(compose_config, reading):
    """The default condition's committed records (Fig 2's 5000 neurons, seeds 0-2) were
    made with tfww, then with sct, both under the calibrated scaling: composed with
    each, each names its stored run directory; the default (sct, joint_range) names
    another directory."""
    runs = ROOT / "runs" / "fig2_ensemble_size"
    for seed in (0, 1, 2):
        point = ["+experiment=fig2_ensemble_size", "n_neurons=5000", f"seed={seed}"]
        calibrated = [*point, f"reading={reading}", "arm.input_scaling.mode=calibrate"]
        tfww = compose_config(*calibrated, "adaptation.input_map=tfww")
        sct = compose_config(*calibrated)
        default = compose_config(*point, f"reading={reading}")
        assert sct.adaptation.input_map == "sct", "the reference's map is the default"
        assert default.arm.input_scaling.mode == "joint_range", "the scaling's default"
        assert (runs / tfww.run_name / "tasks.parquet").exists()
        assert (runs / sct.run_name / "tasks.parquet").exists()
        assert len({sct.run_name, tfww.run_name, default.run_name}) == 3


def test_the_joint_range_keys_do_not_enter_the_digest_of_other_scalings(compose_config):
    calibrated = compose_config("arm.input_scaling.mode=calibrate")
    for key, value in (("velocity_bounds", "[1,1,1,1,1]"), ("range_margin", "0.3")):
        changed = compose_config(
            "arm.input_scaling.mode=calibrate", f"arm.input_scaling.{key}={value}"
        )
        assert changed.run_name == calibrated.run_name
        assert (
            compose_config(f"arm.input_scaling.{key}={value}").run_name != compose_config().run_name
        ), "under joint_range the key is the run's"


def test_the_map_does_not_enter_the_digest_of_other_adaptive_terms(compose_config):
    for term in ("integral", "none"):
        default = compose_config(f"adaptation={term}")
        assert (
            default.run_name
            == compose_config(f"adaptation={term}", "adaptation.input_map=tfww").run_name
        )


def test_a_key_of_the_command_line_replaces_the_sweeps_own_values():
    """As Hydra's basic sweeper: ``n_neurons=5000`` beside a sweep over 2500,5000,10000 is
    one point, not three copies of it; a new key adds a dimension in its place."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    from neuroarm.sweep import sweep_points

    parsed = OverridesParser.create().parse_overrides(
        ["n_neurons=2500,5000,10000", "seed=0,1", "n_neurons=5000", "n_targets=4"]
    )
    assert list(sweep_points(parsed)) == [
        ["n_neurons=5000", "seed=0", "n_targets=4"],
        ["n_neurons=5000", "seed=1", "n_targets=4"],
    ]


@pytest.mark.parametrize(
    "key", ["tau_input", "tau_output", "tau_training", "pes_pre_synapse", "tau_rc"]
)
@pytest.mark.parametrize("value", [0.0, -0.01])
def test_every_time_constant_must_be_positive(tiny_config, key, value):
    with pytest.raises(ConfigError, match=rf"adaptation\.{key}={value} is not allowed"):
        validate(tiny_config(f"adaptation.{key}={value}"))


def test_a_time_constant_just_above_zero_is_accepted(tiny_config):
    validate(tiny_config("adaptation.tau_input=1e-6"))


def test_integral_gains_without_the_integral_term_are_refused(tiny_config):
    cfg = tiny_config("adaptation=integral")
    cfg.adaptation.name = "network"  # the network, with the integral term's gains left set
    with pytest.raises(ConfigError, match=r"adaptation\.integral=.*only with adaptation=integral"):
        validate(cfg)


def test_the_targets_can_have_their_own_seed(tiny_config):
    """task.target_seed draws the targets alone: a run with seed 1 and target_seed 0 has
    seed 0's targets; null (the default) and target_seed == seed are one run."""
    from neuroarm.config.arm_checks import checked_arm

    seed0 = checked_arm(tiny_config("seed=0")).targets
    seed1 = checked_arm(tiny_config("seed=1")).targets
    moved = checked_arm(tiny_config("seed=1", "task.target_seed=0")).targets
    np.testing.assert_array_equal(moved, seed0)
    assert not np.array_equal(seed1, seed0)
    same = tiny_config("seed=1", "task.target_seed=1")
    assert same.run_name == tiny_config("seed=1").run_name
    assert tiny_config("seed=1", "task.target_seed=0").run_name != same.run_name


@pytest.mark.parametrize(
    ("key", "value", "allowed"),
    [("seed", 2**32 - 1, True), ("seed", 2**32, False), ("seed", -1, False),
     ("task.target_seed", 2**32, False), ("task.target_seed", 2**32 - 1, True)],
)  # fmt: skip
def test_seeds_are_bounded_as_numpy_bounds_them(tiny_config, key, value, allowed):
    cfg = tiny_config(f"{key}={value}")
    if allowed:
        validate(cfg)
    else:
        with pytest.raises(ConfigError, match=rf"{key}={value} is not allowed"):
            validate(cfg)


@pytest.mark.parametrize(("value", "allowed"), [(2, True), (3, True), (1, False), (4, False)])
def test_test_targets_lie_between_two_and_n_targets(tiny_config, value, allowed):
    cfg = tiny_config("n_targets=3", f"task.test_targets={value}")
    if allowed:
        validate(cfg)
    else:
        with pytest.raises(ConfigError, match=r"task.test_targets=\d is not allowed"):
            validate(cfg)


def test_the_reports_grids_are_the_experiment_files_sweeps():
    """The analysis reads each figure's grid from its experiment file: the paper's values
    in its panels' order (its Figs 2-5: Fig 3 is A 1e-3, B 1e-5, C 1e-4, D 5e-5; and the
    load sensitivity's two loads x five rates), by hand."""
    from neuroarm.studies.common.experiments import EXPERIMENTS

    grids = {exp.name: exp.values for exp in EXPERIMENTS}
    assert grids["fig2_ensemble_size"] == (2500, 5000, 10000)
    assert grids["fig3_learning_rate"] == (1e-3, 1e-5, 1e-4, 5e-5)
    assert grids["fig4_target_count"] == (4, 5, 6, 7, 8, 9)
    assert grids["fig5_training_variants"] == ("no_learning", "frozen_test", "test_only", "paper")
    rates = (1e-3, 1e-4, 5e-5, 1e-5, 0.0)
    assert grids["load_sensitivity"] == tuple(
        (load, lr) for load in ("extra_gravity", "point_mass") for lr in rates
    )
