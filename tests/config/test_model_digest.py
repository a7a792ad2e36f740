"""An external arm model is part of a run's identity: its content (every file MuJoCo reads
for it) enters the digest, so an edited model never reuses or resumes the old record;
the shipped models keep the digests their committed records have."""

import shutil

import pytest

from neuroarm.config import digest
from neuroarm.plant.arm import is_shipped, model_path

INCLUDING = """<mujoco model="two parts">
  <include file="part.xml"/>
</mujoco>
"""
PART = """<mujoco>
  <worldbody>
    <body name="EE" pos="0 0 1">
      <joint name="j0" type="hinge" axis="0 0 1"/>
      <geom type="sphere" size="0.05" mass="{mass}"/>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.mark.parametrize(
    "model, shipped",
    [
        ("jaco2", True),
        ("twolink", True),
        ("jaco3", False),
        ("jaco2.xml", False),
        ("/a/b.xml", False),
    ],
)
def test_a_shipped_model_is_named_by_name_only(model, shipped):
    assert is_shipped(model) is shipped


def test_the_shipped_models_digest_is_unchanged(compose_config):
    # the default run's digest, as runs/index.csv and the issue record it
    assert compose_config().run_name.endswith("_ad5ccfce")
    assert "model_content" not in digest.run_defining(compose_config())["arm"]


def test_an_edited_external_model_names_a_new_run(compose_config, tmp_path):
    copy = tmp_path / "arm.xml"
    shutil.copy(model_path("jaco2"), copy)
    before = compose_config(f"arm.model={copy}").run_name
    assert before != compose_config().run_name
    text = copy.read_text()
    assert 'mass="1.01' in text
    copy.write_text(text.replace('mass="1.01', 'mass="3.01', 1))
    after = compose_config(f"arm.model={copy}").run_name
    assert after != before
    copy.write_text(text)  # the same content again: the same run
    assert compose_config(f"arm.model={copy}").run_name == before


def test_an_edited_included_file_changes_the_digest(tmp_path):
    main, part = tmp_path / "main.xml", tmp_path / "part.xml"
    main.write_text(INCLUDING)
    part.write_text(PART.format(mass=1.0))
    first = digest.external_model_digest(str(main))
    part.write_text(PART.format(mass=2.0))
    digest._compiled_digest.cache_clear()  # a new process: the next command
    assert digest.external_model_digest(str(main)) != first
    part.write_text(PART.format(mass=1.0))
    digest._compiled_digest.cache_clear()
    assert digest.external_model_digest(str(main)) == first
