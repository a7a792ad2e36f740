"""Every refusal is one line that names the right key, the right path and what was left
undone, and a refused run leaves no folder behind."""

import errno
import subprocess
import sys

import pytest
from conftest import ROOT, TINY

from neuroarm.cli import describe, exit_on_config_error
from neuroarm.config.arm_checks import checked_arm
from neuroarm.config.validation import ConfigError
from neuroarm.recording.build import run_dir_of
from neuroarm.recording.lock import NotWritable


def _cli(*args: str, cwd, script: str = "reproduce/run.py") -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / script), *args],
        cwd=cwd, capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip


@pytest.mark.parametrize(
    ("override", "key"),
    [("arm.ee_body=NOPE", "arm.ee_body='NOPE'"), ("arm.home_keyframe=away", "arm.home_keyframe")],
)
def test_a_missing_body_or_keyframe_is_named_by_its_own_key(compose_config, override, key):
    with pytest.raises(ConfigError) as refused:
        checked_arm(compose_config(override))
    assert str(refused.value).startswith(key), refused.value


def test_an_external_model_that_does_not_parse_is_one_line_naming_arm_model(
    compose_config, tmp_path
):
    broken = tmp_path / "broken.xml"
    broken.write_text("<mujoco><worldbody>")
    cfg = compose_config(f"arm.model={broken}")
    with pytest.raises(Exception) as raised:
        run_dir_of(cfg)  # the run name's digest compiles the model
    line = describe(raised.value)
    assert line is not None and "\n" not in line
    assert line.startswith(f"arm.model='{broken}' is not allowed: MuJoCo cannot compile it")


def test_an_unknown_group_option_lists_the_options_and_not_the_schema(compose_config):
    with pytest.raises(Exception) as raised:
        compose_config("arm=ur5")
    line = describe(raised.value)
    assert "Available options in 'arm': jaco2 twolink" in line, line
    assert "base_arm" not in line


def test_a_results_root_under_a_file_names_the_file(tmp_path):
    file = tmp_path / "file"
    file.touch()
    error = OSError(errno.ENOTDIR, "Not a directory", str(file / "x" / "default" / "run"))
    assert NotWritable.line(error).startswith(f"{file} is a file, not a directory")


def test_a_disk_that_fills_mid_run_is_one_line_and_status_5(capsys):
    with pytest.raises(SystemExit) as stopped, exit_on_config_error():
        raise OSError(errno.ENOSPC, "No space left on device")
    assert stopped.value.code == 5
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith("neuroarm: a file under results_root cannot be written")


def test_a_refused_run_leaves_no_results_root(tmp_path):
    result = _cli(*TINY, "arm.ee_body=NOPE", "results_root=fresh", cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        "neuroarm: invalid config: arm.ee_body='NOPE' is not allowed: Arm: the model has no "
        "body named 'NOPE'"
    ]
    assert not (tmp_path / "fresh").exists()


def test_a_stopped_sweep_names_the_points_it_did_not_finish(tmp_path):
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "b").touch()  # experiment b's folder cannot be made
    sweep = ("-m", *TINY, "record.plots=false", "experiment_name=a,b,c")
    result = _cli(*sweep, cwd=tmp_path)
    assert result.returncode == 5
    assert result.stderr.strip().splitlines()[-2:] == [
        "neuroarm: results/b is a file, not a directory; choose a results_root that is a directory",
        "neuroarm: the sweep stopped with 2 of 3 point(s) unfinished (the same command runs "
        "them): experiment_name=b; experiment_name=c",
    ]


def test_comparing_a_missing_record_is_one_line_and_status_4(tmp_path):
    result = _cli(str(tmp_path / "nowhere"), str(tmp_path / "elsewhere"), cwd=tmp_path,
                  script="analysis/same_record.py")  # fmt: skip
    assert result.returncode == 4
    [line] = result.stderr.strip().splitlines()
    assert line.startswith(f"neuroarm: same_record: {tmp_path / 'nowhere'}")
