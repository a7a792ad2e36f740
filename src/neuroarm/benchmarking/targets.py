"""The speed targets against the committed benchmark results (``benchmarks/targets.py``).

    Measures nothing. It reads the tables the benchmarks wrote to ``benchmarks/results/``
(``step_time``, ``roofline``, ``kernel_passes``, ``rare_pass``, ``loop_profile``,
``loop_profile_32``, ``grid_time``, ``grid_time_32``, ``grid_e2e``, ``grid_e2e_32``,
``busy_machine`` and ``busy_machine_long``, each ``<name>[.<host>].md``) and
writes ``targets[.<host>].md``: per target the measured value, met or missed, and the
measured parts of the gap where one is missed. Every number is one of those files'
cells, or a sum, difference or ratio of them named in the row; the header names each
file's commit, date and load. The targets (5 x 5000 neurons, both threads):

- the closed loop's non-network part (closed loop less network, ``step_time``)
  <= 15 us per step at both precisions;
- the closed loop <= 70 us at 32 bits and <= 125 us at 64 bits (``step_time``);
- the 32-bit network >= 20x nengo's 64-bit reference (``step_time``) and >= half of
  its roofline bound (``roofline``'s achieved fraction);
- a seed of the paper's grid, one run at a time, <= 28 min at 32 bits and <= 50 min
  at 64 bits: timed, the span from the first run's start to the last one's finish of
  ``grid_e2e[_32]`` (grid_estimate ``--name grid_e2e`` on the results root one ``make
  reproduce`` filled from empty); else predicted, ``grid_time[_32]``'s predicted column
  summed, and the row says so;
- beside one competing process, the default thread policy no slower than one thread
  alone (``busy_machine``'s ratio of ``null``, busy, to ``1``, alone; a second row from
  ``busy_machine_long``'s longer runs where measured).
"""

from __future__ import annotations

import re

from neuroarm.benchmarking.result_tables import LOAD, Result, number

NON_NETWORK_US = 15.0
CLOSED_LOOP_US = {32: 70.0, 64: 125.0}
NETWORK_RATIO = 20.0
BOUND_FRACTION = 0.5
GRID_MIN = {32: 28.0, 64: 50.0}
BUSY_RATIO = 1.0


def _row(rows: list[dict[str, str]], column: str, value: str) -> dict[str, str]:
    for row in rows:
        if row[column] == value:
            return row
    raise KeyError(f"no row with {column} = {value!r}")


def _verdict(met: bool) -> str:
    return "met" if met else "missed"


def at_most(value: float, limit: float, digits: int) -> str:
    """``met`` if ``value`` as shown (rounded to ``digits``) is at most ``limit``."""
    return _verdict(round(value, digits) <= limit)


def at_least(value: float, limit: float, digits: int) -> str:
    """``met`` if ``value`` as shown (rounded to ``digits``) is at least ``limit``."""
    return _verdict(round(value, digits) >= limit)


def step_rows(found: dict[str, Result]) -> list[tuple[str, str, str, str]]:
    """The per-step targets from step_time, the roofline and the kernel's passes."""
    rows = []
    steps = found["step_time"].table("Time per 1 ms step")
    profile = {64: found.get("loop_profile"), 32: found.get("loop_profile_32")}
    for bits in (64, 32):
        row = _row(steps, "precision", f"{bits} bits")
        network, loop = _network_and_loop(row)
        rest = loop - network
        parts = ""
        if profile[bits] is not None:
            parts = "; " + profile_parts(profile[bits])
        rows.append((
            f"non-network part <= {NON_NETWORK_US:.0f} us, {bits} bits",
            f"{rest:.1f} us",
            at_most(rest, NON_NETWORK_US, 1),
            f"closed loop {loop:.1f} less network {network:.1f} (step_time){parts}",
        ))  # fmt: skip
    bounds = found.get("roofline")
    for bits in (32, 64):
        row = _row(steps, "precision", f"{bits} bits")
        network, loop = _network_and_loop(row)
        reason = f"the network alone {network:.1f} us ({100 * network / loop:.0f}% of it)"
        if bounds is not None:
            bound = _row(_rows_of(bounds, bits), "size", "5x5000")
            reason += (f", {bound['achieved fraction']} of its roofline bound "
                       f"({1e3 * number(bound['bound [ms]']):.1f} us)")  # fmt: skip
        rows.append((f"closed loop <= {CLOSED_LOOP_US[bits]:.0f} us, {bits} bits",
                     f"{loop:.1f} us", at_most(loop, CLOSED_LOOP_US[bits], 1), reason))  # fmt: skip
    ratio = number(_row(found["step_time"].table("The fused 32-bit network"), "size", "5x5000")
                   ["vs nengo at 64 bits"])  # fmt: skip
    nengo = 1e3 * number(_row(steps, "precision", "64 bits")["network: nengo"])
    fused = 1e3 * number(_row(steps, "precision", "32 bits")["network: fused"])
    rows.append((
        f"32-bit network >= {NETWORK_RATIO:.0f}x nengo's 64-bit reference",
        f"{ratio:.1f}x",
        at_least(ratio, NETWORK_RATIO, 1),
        f"nengo {nengo:.1f} us / fused {fused:.1f} us (step_time); {NETWORK_RATIO:.0f}x "
        f"needs the fused network at {nengo / NETWORK_RATIO:.1f} us",
    ))  # fmt: skip
    if bounds is not None:
        rows.append(bound_row(bounds, found.get("kernel_passes"), found.get("rare_pass")))
    return rows


def profile_parts(profile: Result) -> str:
    """The non-network parts of loop_profile's table in words: each in the loop, alone
    (and after a pause or a sweep where measured), and the sum of their times alone."""
    timed = profile.table("Where a closed-loop step's time goes")
    parts = [r for r in timed if r["part"] not in ("network", "step")]
    columns = [c for c in timed[0] if c not in ("part", "in the loop")]
    words = [
        f"{r['part']} {r['in the loop']} in the loop"
        + "".join(f" / {r[c]} {c.removeprefix('alone, ')}" for c in columns if r.get(c))
        for r in parts
    ]
    alone = sum(number(r["alone"]) for r in parts if r.get("alone"))
    return (f"the Python step's parts [us] (loop_profile): {'; '.join(words)}; "
            f"the parts alone sum to {alone:.1f}")  # fmt: skip


def _network_and_loop(row: dict[str, str]) -> tuple[float, float]:
    """The fused network's and the fused closed loop's step [us] of a step_time row [ms]."""
    return 1e3 * number(row["network: fused"]), 1e3 * number(row["closed loop: fused"])


def _rows_of(bounds: Result, bits: int) -> list[dict[str, str]]:
    return [r for r in bounds.table("The fused network step against the bound")
            if r["precision"] == f"{bits} bits"]  # fmt: skip


def bound_row(
    bounds: Result, passes: Result | None, rare: Result | None
) -> tuple[str, str, str, str]:
    """The 32-bit network against half its roofline bound, with the passes' fractions
    and the rare pass's parts."""
    fractions = {r["size"]: number(r["achieved fraction"]) for r in _rows_of(bounds, 32)}
    reason = "per size: " + ", ".join(f"{size} {value:.2f}" for size, value in fractions.items())
    if passes is not None:
        table = passes.table("5 x 5000 at 32 bits, per pass")
        reason += "; 5x5000 per pass on 2 threads (kernel_passes), time against bound [us]: " + (
            ", ".join(
                f"{r['pass']} {r['2 threads: time [us]']} against {r['2 threads: bound [us]']}"
                for r in table
                if r["pass"] not in ("serial head and tail", "whole kernel")
            )
        )
    if rare is not None:
        reason += "; " + rare_parts(rare)
    worst = fractions["5x5000"]
    return (f"32-bit network >= {BOUND_FRACTION} of its roofline bound (5x5000)",
            f"{worst:.2f}", at_least(worst, BOUND_FRACTION, 2), reason)  # fmt: skip


def rare_parts(rare: Result) -> str:
    """The 32-bit rare pass's parts on one thread (rare_pass) in words."""
    table = {r["part"]: r["time [us]"] for r in rare.table("5 x 5000 at 32 bits, 1 thread")}
    return (
        f"the rare pass on 1 thread {table['rare pass']} us (rare_pass): gathering its flagged "
        f"neurons {table['gathering alone']}, expm1 and log1p alone "
        f"{table['expm1 and log1p alone']}, the rest (their branches, resets, the spikes' "
        f"weights) {table['the rest']}"
    )


def grid_rows(found: dict[str, Result]) -> list[tuple[str, str, str, str]]:
    """A seed of the paper's grid against its time: timed (grid_e2e[_32]) where measured,
    else predicted (grid_time[_32]'s predicted column summed)."""
    rows = []
    for bits, name, timed in ((32, "grid_time_32", "grid_e2e_32"), (64, "grid_time", "grid_e2e")):
        label = f"a seed of the grid <= {GRID_MIN[bits]:.0f} min, {bits} bits"
        span = timed_span(found[timed]) if timed in found else None
        if span is not None:
            rows.append((label, f"{span:.1f} min (timed)", at_most(span, GRID_MIN[bits], 1),
                         f"make reproduce's runs into an empty results root, from the first "
                         f"start to the last finish ({timed})"))  # fmt: skip
            continue
        if name not in found:
            rows.append((label, "not measured", "not measured", f"no {name}.md"))
            continue
        table = found[name].table("The grid of make reproduce")
        predicted = sum(number(r["predicted [min]"]) for r in table)
        rows.append((
            label,
            f"{predicted:.1f} min (predicted)",
            at_most(predicted, GRID_MIN[bits], 1) + " (predicted, not timed end to end)",
            f"the {len(table)} runs' predicted minutes summed ({name}): their steps per task "
            "from the records times the closed loop's step measured with it",
        ))  # fmt: skip
    return rows


SPAN = re.compile(r"\(([\d.]+) min\) from the first start to the last finish")


def timed_span(result: Result) -> float | None:
    """The span [min] of a grid timed end to end (grid_estimate's ``grid_e2e`` files, read
    from a results root that one ``make reproduce`` filled): None unless every run of its
    table was made or reused there."""
    table = result.table("The grid of make reproduce")
    if not all(row["measured [min]"] for row in table):
        return None
    for line in result.lines:
        found = SPAN.search(line)
        if found:
            return float(found.group(1))
    return None


BUSY_CAPTION = "A run's time per step alone and beside other work"
RATIO = re.compile(r"\((\d+(?:\.\d+)?)x\)")


def cell_ratio(cell: str) -> float:
    """The ratio in a cell's parentheses: ``"0.133 (1.01x)"`` -> 1.01."""
    found = RATIO.search(cell)
    if found is None:
        raise ValueError(f"no ratio in the cell {cell!r}")
    return float(found.group(1))


RUN_LENGTH = re.compile(r"the default run, ([^(]+?) \(")


def busy_rows(found: dict[str, Result]) -> list[tuple[str, str, str, str]]:
    """The default thread policy beside one busy process against one thread alone: from
    busy_machine's short runs, and from busy_machine_long's longer runs where measured."""
    label = f"default threads beside one busy process <= {BUSY_RATIO:.2f}x one thread alone"
    if "busy_machine" not in found:
        return [(label, "not measured", "not measured", "no busy_machine.md")]
    rows = []
    for name in ("busy_machine", "busy_machine_long"):
        if name not in found:
            continue
        caption = found[name].caption(BUSY_CAPTION)
        table = found[name].tables[caption]
        default, single = _row(table, "threads", "null"), _row(table, "threads", "1")
        ratio = cell_ratio(default["busy"])  # the benchmark's, of its unrounded medians
        length = RUN_LENGTH.search(caption)
        runs = f"runs of {length.group(1)}" if length else "its runs"
        rows.append((
            label if name == "busy_machine" else f"{label}, longer runs",
            f"{ratio:.2f}x",
            at_most(ratio, BUSY_RATIO, 2),
            f"threads null, busy {default['busy']} ms against threads 1, alone "
            f"{single['alone']} ms; threads 1, busy {single['busy']} ms ({name}: {runs})",
        ))  # fmt: skip
    return rows


def markdown(found: dict[str, Result]) -> str:
    """The header (each source's commit, date and load) and the targets table."""
    lines = [
        "- computed by: `python benchmarks/targets.py` (it measures nothing; its sources:)",
        *(f"- {name}.md: commit {r.header.get('commit', '?')}, {r.header.get('date', '?')}, "
          f"other processes' CPU {r.header.get(LOAD, '?')}" for name, r in found.items()),
        "",
        "### The speed targets (5 x 5000 neurons, both threads) against these measurements",
        "",
        "| target | measured | verdict | the measured parts |",
        "|---|---|---|---|",
    ]  # fmt: skip
    rows = [*step_rows(found), *grid_rows(found), *busy_rows(found)]
    lines += [f"| {' | '.join(row)} |" for row in rows]
    return "\n".join(lines) + "\n"
