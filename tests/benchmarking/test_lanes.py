"""Runs per hour in lanes or one at a time: the arithmetic by hand, the scheduler timed
on stand-in runs that only sleep."""

import textwrap

import pytest

from neuroarm.benchmarking.lanes import LANES, ONE_AT_A_TIME, Block, lanes_table, run_block


def test_runs_per_hour_and_the_ratio_by_hand():
    blocks = [Block(LANES, (0, 1, 2, 3), 240.0), Block(ONE_AT_A_TIME, (0, 1, 2, 3), 320.0)]
    assert blocks[0].runs_per_hour == pytest.approx(60.0)  # 4 runs in 4 minutes
    assert blocks[1].runs_per_hour == pytest.approx(45.0)  # 4 runs in 5 1/3 minutes
    table = lanes_table(blocks)
    assert "| 0 | two lanes (1 thread each) | 0, 1, 2, 3 | 4.00 | 60.0 |" in table
    assert "1.33x; faster here: two lanes" in table


def test_one_at_a_time_wins_where_its_median_is_higher():
    blocks = [Block(LANES, (0, 1), 100.0), Block(LANES, (0, 1), 300.0),
              Block(ONE_AT_A_TIME, (0, 1), 150.0)]  # fmt: skip
    # lanes: 72 and 24 runs/h, median 48; one at a time 48: not above 1, so not lanes
    assert "1.00x; faster here: one at a time" in lanes_table(blocks)


@pytest.fixture
def sleeper(tmp_path):
    script = tmp_path / "run.py"
    script.write_text(
        textwrap.dedent("""
        import sys, time
        assert sys.argv[1].startswith("seed=")
        time.sleep(0.6)
    """)
    )
    return script


def test_the_lanes_run_two_at_a_time(sleeper, tmp_path):
    lanes = run_block(sleeper, LANES, (0, 1, 2, 3), tmp_path, [])
    serial = run_block(sleeper, ONE_AT_A_TIME, (0, 1, 2, 3), tmp_path, [])
    # four 0.6 s runs: two rounds of two in lanes (about 1.2 s plus starts), four one
    # after another (about 2.4 s plus starts)
    assert 1.2 <= lanes.span_s < serial.span_s - 0.9
    assert serial.span_s >= 2.4


def test_a_failed_run_is_an_error(tmp_path):
    script = tmp_path / "fails.py"
    script.write_text("import sys\nsys.exit('bad override')\n")
    with pytest.raises(RuntimeError, match="bad override"):
        run_block(script, ONE_AT_A_TIME, (0,), tmp_path, [])
