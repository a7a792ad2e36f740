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
    """A stand-in run that sleeps 0.3 s and writes when it ran to ``<root>/<seed>.txt``."""
    script = tmp_path / "run.py"
    script.write_text(
        textwrap.dedent("""
        import sys, time
        from pathlib import Path
        args = dict(a.split("=", 1) for a in sys.argv[1:])
        start = time.monotonic()
        time.sleep(0.3)
        Path(args["results_root"], args["seed"] + ".txt").write_text(f"{start} {time.monotonic()}")
    """)
    )
    return script


def _most_at_once(root) -> int:
    """The most stand-in runs that were running at one instant (from their start and end)."""
    spans = [tuple(map(float, p.read_text().split())) for p in root.glob("*.txt")]
    return max(sum(s <= start < e for s, e in spans) for start, _ in spans)


@pytest.mark.parametrize(("mode", "at_once"), [(LANES, 2), (ONE_AT_A_TIME, 1)])
def test_the_lanes_run_two_at_a_time_and_one_at_a_time_runs_alone(sleeper, tmp_path, mode, at_once):
    root = tmp_path / "root"
    root.mkdir()
    block = run_block(sleeper, mode, (0, 1, 2, 3), root, [])
    assert sorted(p.stem for p in root.glob("*.txt")) == ["0", "1", "2", "3"]  # each ran once
    assert _most_at_once(root) == at_once
    assert block.span_s >= 0.3 * 4 / at_once  # the block's clock covers its runs


def test_a_failed_run_is_an_error(tmp_path):
    script = tmp_path / "fails.py"
    script.write_text("import sys\nsys.exit('bad override')\n")
    with pytest.raises(RuntimeError, match="bad override"):
        run_block(script, ONE_AT_A_TIME, (0,), tmp_path, [])
