"""neuroarm.benchmarking.targets judges the speed targets from the committed results' tables:
hand-written tables in the benchmarks' formats, each target just inside, at and just
outside its threshold, and the committed targets files as their sources make them."""

from pathlib import Path

import pytest

from neuroarm.benchmarking import result_tables, targets

RESULTS_DIR = Path(__file__).resolve().parents[2] / "benchmarks" / "results"

HEADER = """- machine: Test CPU, 2 cores
- date: 2026-01-01 00:00 UTC
- commit: abc1234
- other processes' CPU use while measuring: 0.1% of 2 cores over 1.0 min (idle)
- command: `python benchmarks/x.py`
"""


def step_time(network_ms: dict[int, float], loop_ms: dict[int, float], ratio: float) -> str:
    rows = "\n".join(
        f"| 5x5000 | {bits} bits | 1.0000 | {network_ms[bits]:.4f} | 9.9x | 1.1000 | "
        f"{loop_ms[bits]:.4f} | 6.6x |"
        for bits in (64, 32)
    )
    return f"""{HEADER}
### Time per 1 ms step [ms] (medians of 5 processes, each the median of 5 x 1000 steps)

| size | precision | network: nengo | fused | ratio | closed loop: nengo | fused | ratio |
|---|---|---|---|---|---|---|---|
{rows}

### The fused 32-bit network against nengo's reference

| size | vs nengo at 64 bits | vs nengo at 32 bits | vs fused at 64 bits |
|---|---|---|---|
| 5x5000 | {ratio:.1f}x | 11.1x | 1.33x |
"""


def roofline(fraction_32: float) -> str:
    return f"""{HEADER}
### The fused network step against the bound (2 threads, learning on)

| size | precision | bound [ms] | measured [ms] | achieved fraction |
|---|---|---|---|---|
| 5x5000 | 64 bits | 0.0409 | 0.0861 | 0.48 |
| 5x5000 | 32 bits | 0.0204 | 0.0582 | {fraction_32:.2f} |
"""


def grid(minutes: list[float]) -> str:
    rows = "\n".join(f"| run {i} | 1060 | 400 | {m:.1f} |  |  |  |" for i, m in enumerate(minutes))
    return f"""{HEADER}
### The grid of make reproduce, reading best_fit, seeds [2], 64 bits: predicted

| run | tasks | steps per task | predicted [min] | measured [min] | measured ms per step | made on |
|---|---|---|---|---|---|---|
{rows}

{len(minutes)} runs (each config once): predicted 0.5 h serially here.
"""


def timed_grid(span_min: float, measured: list[str]) -> str:
    rows = "\n".join(f"| run {i} | 1060 | 400 | 2.0 | {m} | 0.200 | Test CPU |"
                     for i, m in enumerate(measured))  # fmt: skip
    return f"""{HEADER}
### The grid of make reproduce, reading best_fit, seeds [0], 32 bits: predicted

| run | tasks | steps per task | predicted [min] | measured [min] | measured ms per step | made on |
|---|---|---|---|---|---|---|
{rows}

3 runs (each config once): predicted 0.10 h serially here; measured for the 3 runs made: \
0.40 h summed, 0.47 h ({span_min:.1f} min) from the first start to the last finish.
"""


def busy(null_busy: float, one_alone: float, test_tasks: int = 10) -> str:
    return f"""{HEADER}
### A run's time per step alone and beside other work: the default run, 1 training cycle \
and {test_tasks} test tasks (ms per step, median of 3 runs per cell, ratio to threads=1 alone)

| threads | alone | busy | second run |
|---|---|---|---|
| null | 0.300 (0.60x) | {null_busy:.3f} ({null_busy / one_alone:.2f}x) | 0.500 (1.00x) |
| 1 | {one_alone:.3f} (1.00x) | 0.420 (0.89x) | 0.425 (0.90x) |
"""


def write(root: Path, **texts: str) -> dict:
    for name, text in texts.items():
        (root / f"{name}.md").write_text(text)
    return result_tables.load(root, None)


def verdicts(found: dict) -> dict[str, str]:
    rows = [*targets.step_rows(found), *targets.grid_rows(found), *targets.busy_rows(found)]
    return {row[0]: row[2] for row in rows}


def test_a_header_and_grouped_columns_are_parsed():
    result = result_tables.parse(step_time({64: 0.1, 32: 0.08}, {64: 0.17, 32: 0.12}, 13.0))
    assert result.header["commit"] == "abc1234"
    row = result.table("Time per 1 ms step")[1]
    # the second "fused" is the closed loop's, not the network's
    assert row["network: fused"] == "0.0800"
    assert row["closed loop: fused"] == "0.1200"
    assert result_tables.number("0.327 (0.69x)") == 0.327
    assert result_tables.number("9.8x") == 9.8
    with pytest.raises(ValueError, match="no number"):
        result_tables.number("n/a")


# the non-network part is 15 us at 0.0850 - 0.0700 ms (a hand-worked difference)
@pytest.mark.parametrize(
    ("loop_32", "verdict"), [(0.0849, "met"), (0.0850, "met"), (0.0851, "missed")]
)
def test_the_non_network_part_at_its_threshold(tmp_path, loop_32, verdict):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.07}, {64: 0.2, 32: loop_32}, 21))
    assert verdicts(found)["non-network part <= 15 us, 32 bits"] == verdict
    assert verdicts(found)["non-network part <= 15 us, 64 bits"] == "missed"  # 100 us
    assert verdicts(found)["closed loop <= 70 us, 32 bits"] == "missed"  # 84.9 us and up


@pytest.mark.parametrize(
    ("loop_64", "verdict"), [(0.1249, "met"), (0.1250, "met"), (0.1251, "missed")]
)
def test_the_closed_loop_at_its_threshold(tmp_path, loop_64, verdict):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.06}, {64: loop_64, 32: 0.07}, 21))
    assert verdicts(found)["closed loop <= 125 us, 64 bits"] == verdict
    assert verdicts(found)["closed loop <= 70 us, 32 bits"] == "met"


@pytest.mark.parametrize(("ratio", "verdict"), [(19.9, "missed"), (20.0, "met"), (20.1, "met")])
def test_the_network_ratio_at_its_threshold(tmp_path, ratio, verdict):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, ratio))
    assert verdicts(found)["32-bit network >= 20x nengo's 64-bit reference"] == verdict


@pytest.mark.parametrize(("fraction", "verdict"), [(0.49, "missed"), (0.50, "met"), (0.51, "met")])
def test_the_roofline_fraction_at_its_threshold(tmp_path, fraction, verdict):
    found = write(
        tmp_path,
        step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
        roofline=roofline(fraction),
    )
    assert verdicts(found)["32-bit network >= 0.5 of its roofline bound (5x5000)"] == verdict


RARE_PASS = f"""{HEADER}
### 5 x 5000 at 32 bits, 1 thread: the rare pass split (1093 of 25000 neurons flagged)

| part | time [us] | share |
|---|---|---|
| rare pass | 24.0 | 1.00 |
| gathering alone | 8.5 | 0.35 |
| expm1 and log1p alone | 6.2 | 0.26 |
| the rest | 9.3 | 0.39 |
| fork and join, not in the rows above | 1.1 | |
"""


def test_the_roofline_row_names_the_rare_pass_parts(tmp_path):
    found = write(
        tmp_path,
        step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
        roofline=roofline(0.35),
        rare_pass=RARE_PASS,
    )
    (row,) = [r for r in targets.step_rows(found) if "roofline bound (5x5000)" in r[0]]
    assert row[3].endswith(
        "; the rare pass on 1 thread 24.0 us (rare_pass): gathering its flagged neurons 8.5, "
        "expm1 and log1p alone 6.2, the rest (their branches, resets, the spikes' weights) 9.3"
    )


# 15 runs of 1.8 min and one of 1.0 +- 0.1: 28.0 min summed at the threshold
@pytest.mark.parametrize(("last", "verdict"), [(0.9, "met"), (1.0, "met"), (1.1, "missed")])
def test_the_grid_sum_at_its_threshold(tmp_path, last, verdict):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  grid_time_32=grid([1.8] * 15 + [last]))  # fmt: skip
    judged = verdicts(found)
    assert (
        judged["a seed of the grid <= 28 min, 32 bits"]
        == f"{verdict} (predicted, not timed end to end)"
    )
    assert judged["a seed of the grid <= 50 min, 64 bits"] == "not measured"


# a grid timed end to end is judged by its span, the prediction left aside
@pytest.mark.parametrize(("span", "verdict"), [(27.9, "met"), (28.0, "met"), (28.1, "missed")])
def test_a_timed_grid_at_its_threshold(tmp_path, span, verdict):
    e2e = timed_grid(span, ["9.0", "reused", "9.5"])
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  grid_time_32=grid([1.0] * 3), grid_e2e_32=e2e)  # fmt: skip
    assert verdicts(found)["a seed of the grid <= 28 min, 32 bits"] == verdict


def test_a_grid_with_a_run_not_made_is_not_timed(tmp_path):
    e2e = timed_grid(10.0, ["9.0", "", "9.5"])
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  grid_time_32=grid([1.0] * 3), grid_e2e_32=e2e)  # fmt: skip
    assert verdicts(found)["a seed of the grid <= 28 min, 32 bits"] == (
        "met (predicted, not timed end to end)"  # 3.0 min predicted
    )


# null beside a busy process against threads 1 alone: 0.400 / 0.400 = 1.00 at the threshold
@pytest.mark.parametrize(
    ("null_busy", "verdict"), [(0.398, "met"), (0.400, "met"), (0.406, "missed")]
)
def test_the_busy_machine_at_its_threshold(tmp_path, null_busy, verdict):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  busy_machine=busy(null_busy, 0.400))  # fmt: skip
    assert (
        verdicts(found)["default threads beside one busy process <= 1.00x one thread alone"]
        == verdict
    )


def test_the_busy_ratio_is_the_benchmarks_not_one_of_rounded_cells(tmp_path):
    # medians 0.1327 and 0.1314 ms print as 0.133 and 0.131, whose ratio is 1.015;
    # the benchmark's own ratio of the medians, 1.0099, prints as 1.01x
    text = busy(0.133, 0.131).replace("0.133 (1.02x)", "0.133 (1.01x)")
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  busy_machine=text)  # fmt: skip
    (row,) = targets.busy_rows(found)
    assert row[1:3] == ("1.01x", "missed")
    assert targets.cell_ratio("0.250 (1.00x)") == 1.0
    with pytest.raises(ValueError, match="no ratio"):
        targets.cell_ratio("0.250")


def test_longer_runs_beside_a_busy_process_are_a_second_row(tmp_path):
    found = write(tmp_path, step_time=step_time({64: 0.1, 32: 0.05}, {64: 0.2, 32: 0.1}, 20),
                  busy_machine=busy(0.440, 0.400),
                  busy_machine_long=busy(0.396, 0.400, 200))  # fmt: skip
    rows = {row[0]: row for row in targets.busy_rows(found)}
    short = rows["default threads beside one busy process <= 1.00x one thread alone"]
    longer = rows["default threads beside one busy process <= 1.00x one thread alone, longer runs"]
    assert short[1:3] == ("1.10x", "missed")  # 0.440 / 0.400
    assert longer[1:3] == ("0.99x", "met")  # 0.396 / 0.400
    assert longer[3].endswith("(busy_machine_long: runs of 1 training cycle and 200 test tasks)")
    assert short[3].endswith("(busy_machine: runs of 1 training cycle and 10 test tasks)")


@pytest.mark.parametrize("path", sorted(RESULTS_DIR.glob("targets*.md")), ids=str)
def test_the_committed_targets_are_their_sources(path):
    host = path.stem.partition(".")[2] or None
    assert path.read_text() == targets.markdown(result_tables.load(RESULTS_DIR, host)), (
        f"{path.name} is stale: run python benchmarks/targets.py"
        + (f" --host {host}" if host else "")
    )
