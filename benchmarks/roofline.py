"""This machine's roofline, and how close the fused network step comes to it (by hand).

    python benchmarks/roofline.py                 # writes benchmarks/results/roofline.md
    python benchmarks/roofline.py --host mybox    # writes roofline.mybox.md beside it

Three measurements, each at 64 and 32 bits, on an otherwise idle machine:

1. **Bandwidth** per memory level: a STREAM triad ``a[i] = b[i] + s * c[i]`` (numba),
   each thread repeating it over its own share of three arrays whose total size fits
   L1, L2, L3 or only memory, with 1 and 2 threads. Bytes counted: 3 x itemsize per
   element (two reads, one write; the write-allocate read is not counted, as in
   STREAM). Per-core levels (L1, L2) give each thread a share that fits its own cache.
2. **Arithmetic**: fused multiply-adds in a loop that stays in L1 (8 dependent FMAs per
   element per pass, 512 elements per thread, vectorised by LLVM), 2 flops per FMA.
3. **The network step**: the ``fused`` kernel at 5 x 2500, 5 x 5000 and 5 x 10000
   neurons, learning on, timed as ``benchmarks/step_time.py`` times it. Its traffic
   and flops per step are counted from its arrays and loops (:func:`network_parts`);
   the bound is ``max(bytes / bandwidth, flops / FMA rate)``, where the bandwidth is
   the triad's at the network's own footprint (its persistent arrays) with the
   network's thread count. The achieved fraction is bound / measured time.

A triad's bandwidth is about the most a loop of loads and stores gets from a level;
the network's loops also branch (rare neurons) and meet the threads' barrier, so a
fraction of 1 is not expected. A last table says where the rest goes, at 5 x 5000:
the whole ``DynamicsAdaptation.step`` against the kernel call with its inputs copied in
(the Python around it), the two taking turns on the same input stream; numba's dispatch
of the kernel's 21 arguments to a function that does nothing; an empty parallel loop
(waking the threads and their barrier); and the kernel on one thread.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results import Recorder

from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.adaptation.scaling import InputScaling

KIB = 1024
LEVELS = {  # total bytes of the triad's three arrays per thread
    "L1": 16 * KIB,
    "L2": 256 * KIB,
    "L3": 8 * KIB * KIB,
    "memory": 512 * KIB * KIB,
}
SHARED_LEVELS = {"L3", "memory"}  # one size in all, shared by the threads
SIZES = ("5x2500", "5x5000", "5x10000")
DTYPES = {64: np.float64, 32: np.float32}


@numba.njit(parallel=True, cache=True)
def _triad(a, b, c, s, repeats, n_threads):
    """Each of n_threads threads repeats the triad over its own contiguous share."""
    share = (a.size + n_threads - 1) // n_threads
    for t in numba.prange(n_threads):
        start = t * share
        stop = min(start + share, a.size)
        # 0-based loops over slices: numba then knows the indices are >= 0 and vectorises
        a_t, b_t, c_t = a[start:stop], b[start:stop], c[start:stop]
        for _ in range(repeats):
            for i in range(stop - start):
                a_t[i] = b_t[i] + s * c_t[i]


@numba.njit(parallel=True, fastmath={"contract"}, cache=True)
def _fma(x, a, b, repeats):
    """Row t (one per thread) gets 8 dependent FMAs per element per pass."""
    for t in numba.prange(x.shape[0]):
        row = x[t]
        for _ in range(repeats):
            for j in range(row.size):
                v = row[j]
                v = v * a + b
                v = v * a + b
                v = v * a + b
                v = v * a + b
                v = v * a + b
                v = v * a + b
                v = v * a + b
                v = v * a + b
                row[j] = v


@numba.njit(cache=True)
def _nothing(*args):
    """Returns at once: what calling a compiled function with these arguments costs."""
    return None


@numba.njit(parallel=True, cache=True)
def _empty_parallel(out):
    """One parallel loop doing almost nothing: the threads' wake-up and barrier."""
    for block in numba.prange(out.size):
        out[block] += 1.0


def _median_us(run, calls: int, repeats: int = 5) -> float:
    """Median over repeats of the mean time [us] of ``calls`` calls of ``run``."""
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(calls):
            run()
        times.append((time.perf_counter() - started) / calls * 1e6)
    return statistics.median(times)


def overheads(simulator, network, inputs, steps: int, repeats: int) -> dict[str, float]:
    """Where a network step's time goes besides streaming its arrays [us per step].

    The three ways of stepping the network take turns, ``steps`` steps each, ``repeats``
    times (medians), on the same cycled input stream, so that a drift of the network's
    state (its activity sets the decoding's work) falls on all of them alike.
    """
    from neuroarm.adaptation.fused_kernel import fused_step

    arguments = simulator.kernel_arguments()
    stream = itertools.cycle(inputs)

    def whole() -> None:
        network.step(*next(stream))

    def kernel() -> None:
        x, u = next(stream)
        simulator.kernel_x[:] = x  # what the step copies in, at the kernel's precision
        np.negative(u, out=simulator.kernel_minus_training)
        fused_step(*arguments)

    threads = numba.get_num_threads()
    ways = {
        "DynamicsAdaptation.step": (whole, threads),
        "the kernel, its inputs copied in": (kernel, threads),
        "the kernel, its inputs copied in, 1 thread": (kernel, 1),
    }
    times: dict[str, list[float]] = {name: [] for name in ways}
    for _ in range(repeats):
        for name, (run, n_threads) in ways.items():
            numba.set_num_threads(n_threads)
            times[name].append(_median_us(run, steps, repeats=1))
    numba.set_num_threads(threads)
    found = {name: statistics.median(values) for name, values in times.items()}
    out = np.zeros(10)
    _nothing(*arguments)
    _empty_parallel(out)
    found["dispatch of its 21 arguments"] = _median_us(lambda: _nothing(*arguments), 20000)
    found["an empty parallel loop"] = _median_us(lambda: _empty_parallel(out), 20000)
    numba.set_num_threads(1)
    found["an empty parallel loop, 1 thread"] = _median_us(lambda: _empty_parallel(out), 20000)
    numba.set_num_threads(threads)
    return found


def _median_rate(run, work: float, calls: int) -> float:
    """Median over calls of work / seconds for one call of ``run``."""
    rates = []
    for _ in range(calls):
        started = time.perf_counter()
        run()
        rates.append(work / (time.perf_counter() - started))
    return statistics.median(rates)


def triad_bandwidth(total_bytes: int, bits: int, threads: int, calls: int = 5) -> float:
    """Sustained triad bandwidth [bytes/s] over three arrays of ``total_bytes`` in all."""
    dtype = DTYPES[bits]
    itemsize = np.dtype(dtype).itemsize
    n = max(total_bytes // (3 * itemsize), threads)
    a, b, c = (np.full(n, value, dtype) for value in (0.0, 1.0, 2.0))
    # about 0.1 s per call, at least 2 passes
    repeats = max(2, int(2e8 / (3 * itemsize * n)))
    numba.set_num_threads(threads)
    _triad(a, b, c, dtype(0.5), 1, threads)
    rate = _median_rate(
        lambda: _triad(a, b, c, dtype(0.5), repeats, threads), 3 * itemsize * n * repeats, calls
    )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rate


def fma_rate(bits: int, threads: int, calls: int = 5) -> float:
    """Measured multiply-add rate [flops/s] (2 per FMA) with ``threads`` threads."""
    dtype = DTYPES[bits]
    x = np.ones((threads, 512), dtype)
    repeats = 20000
    numba.set_num_threads(threads)
    _fma(x, dtype(0.999999), dtype(1e-7), 1)
    rate = _median_rate(
        lambda: _fma(x, dtype(0.999999), dtype(1e-7), repeats), 16 * x.size * repeats, calls
    )
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rate


@dataclass(frozen=True)
class Part:
    """One part of the network step: bytes moved and flops per step."""

    name: str
    bytes: float
    flops: float
    how: str


def network_parts(simulator, spikes_per_step: float, learning: bool = True) -> list[Part]:
    """Traffic and flops of one ``fused_step`` call, counted from its arrays and loops.

    Bytes are the compulsory traffic of the persistent arrays: each read once per
    step, each changed one written once (``b`` = itemsize, N = all neurons, d = input
    dimensions, o = outputs). The per-block current J (a few tens of KiB) stays in L1
    or L2 and is not counted, nor is a second read of an array a block has just read.
    Flops count additions, multiplications, subtractions and min/max as one each.
    """
    n_ensembles, dimensions, n_neurons = simulator.enc.shape
    n_output = simulator.decoders.shape[1]
    b = simulator.enc.itemsize
    total = n_ensembles * n_neurons
    pes = learning
    return [
        Part(
            "encoding",
            total * (dimensions + 1) * b,
            total * (2 * dimensions + 1),
            "J = bias + enc @ xf: read enc (N d b) and bias (N b); 2d + 1 flops per neuron",
        ),
        Part(
            "PES",
            total * 2 * n_output * b if pes else 0.0,
            total * 2 * n_output if pes else 0.0,
            "W += outer(alpha e, p): read and write W (2 N o b); 2o flops per neuron",
        ),
        Part(
            "neuron update",
            total * (4 * b + 2),
            total * 8,
            "LIF: read and write v and rt (4 N b), write spiked and rare flags (2 N bytes)",
        ),
        Part(
            "filters",
            total * 2 * b,
            total * 1,
            "PES pre-synapse p = p a + b s: read and write p (2 N b)",
        ),
        Part(
            "decoding",
            spikes_per_step * n_output * 64,
            spikes_per_step * 2 * n_output,
            "W @ s over this step's spikes: o cache lines of 64 bytes per spike",
        ),
    ]


def footprint(simulator) -> int:
    """Bytes of the arrays the kernel streams every step."""
    arrays = (
        simulator.enc, simulator.bias, simulator.voltage, simulator.refractory,
        simulator.pre, simulator.decoders, simulator.spiked, simulator.rare,
    )  # fmt: skip
    return int(sum(array.nbytes for array in arrays))


def network_step_time(size: str, bits: int, steps: int, repeats: int, warmup: int):
    """Median ms per fused step (learning on), the spikes per step, the simulator, the
    network and its timed inputs."""
    n_ensembles, n_neurons = (int(v) for v in size.split("x"))
    network = DynamicsAdaptation(
        10, 5, n_neurons, n_ensembles, learning_rate=5e-5, seed=0, backend="fused",
        precision=bits,
    )  # fmt: skip
    scaling = InputScaling(np.zeros(10), np.ones(10))
    rng = np.random.default_rng(0)
    q = rng.normal(size=5)
    inputs = []
    for step in range(warmup + steps * repeats):
        q = q + 0.02 * rng.normal(size=5)
        inputs.append((scaling(np.sin(q), np.cos(q)), 2.0 * np.sin(0.004 * step + np.arange(5))))
    for x, u in inputs[:warmup]:
        network.step(x, u)
    simulator = network.simulator
    simulator.spike_count[:] = 0
    times = []
    for r in range(repeats):
        chunk = inputs[warmup + r * steps : warmup + (r + 1) * steps]
        started = time.perf_counter()
        for x, u in chunk:
            network.step(x, u)
        times.append((time.perf_counter() - started) / steps * 1e3)
    spikes = float(simulator.spike_count.sum()) / (steps * repeats)
    return statistics.median(times), spikes, simulator, network, inputs[warmup:]


def _gb(rate: float) -> str:
    return f"{rate / 1e9:.1f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=list(SIZES))
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--warmup", type=int, default=500)
    parser.add_argument("--host", help="suffix of the results file, for another machine")
    args = parser.parse_args()
    recorder = Recorder("roofline", "python benchmarks/roofline.py " + " ".join(sys.argv[1:]))
    threads_max = numba.config.NUMBA_NUM_THREADS
    thread_counts = sorted({1, threads_max})

    bandwidth = {}
    lines = [
        "### Triad bandwidth [GB/s]",
        "",
        "| level | bytes per thread | " + " | ".join(
            f"{bits} bits, {t} thread{'s' if t > 1 else ''}"
            for bits in DTYPES for t in thread_counts
        ) + " |",
        "|---|---|" + "---|" * (len(DTYPES) * len(thread_counts)),
    ]  # fmt: skip
    for level, size in LEVELS.items():
        cells = []
        for bits in DTYPES:
            for threads in thread_counts:
                total = size if level in SHARED_LEVELS else size * threads
                bandwidth[level, bits, threads] = triad_bandwidth(total, bits, threads)
                cells.append(_gb(bandwidth[level, bits, threads]))
        shown = "shared" if level in SHARED_LEVELS else f"{size // KIB} KiB"
        lines.append(f"| {level} | {shown} | " + " | ".join(cells) + " |")
    recorder.add("\n".join(lines) + "\n")

    flops = {(bits, t): fma_rate(bits, t) for bits in DTYPES for t in thread_counts}
    lines = [
        "### Fused multiply-add rate [GFlop/s]",
        "",
        "| precision | " + " | ".join(f"{t} thread{'s' if t > 1 else ''}" for t in thread_counts)
        + " |",
        "|---|" + "---|" * len(thread_counts),
    ]  # fmt: skip
    for bits in DTYPES:
        lines.append(
            f"| {bits} bits | " + " | ".join(_gb(flops[bits, t]) for t in thread_counts) + " |"
        )
    recorder.add("\n".join(lines) + "\n")

    summary = [
        f"### The fused network step against the bound ({threads_max} threads, learning on)",
        "",
        "| size | precision | footprint [MiB] | triad at it [GB/s] | bytes per step [MB] | "
        "flops per step [M] | bound [ms] | measured [ms] | achieved fraction |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    details = []
    for size in args.sizes:
        for bits in DTYPES:
            measured, spikes, simulator, network, inputs = network_step_time(
                size, bits, args.steps, args.repeats, args.warmup
            )
            parts = network_parts(simulator, spikes)
            moved = sum(part.bytes for part in parts)
            work = sum(part.flops for part in parts)
            at = triad_bandwidth(footprint(simulator), bits, threads_max)
            bound = max(moved / at, work / flops[bits, threads_max]) * 1e3
            summary.append(
                f"| {size} | {bits} bits | {footprint(simulator) / 2**20:.2f} | {_gb(at)} | "
                f"{moved / 1e6:.2f} | {work / 1e6:.2f} | {bound:.4f} | {measured:.4f} | "
                f"{bound / measured:.2f} |"
            )
            if size == "5x5000":
                details.append(
                    {"bits": bits, "parts": parts, "bandwidth": at, "spikes": spikes,
                     "bound_us": bound * 1e3,
                     "overheads": overheads(simulator, network, inputs, args.steps, args.repeats)}
                )  # fmt: skip
    recorder.add("\n".join(summary) + "\n")
    for detail in details:
        bits, parts, at, spikes = (detail[k] for k in ("bits", "parts", "bandwidth", "spikes"))
        lines = [
            f"### 5 x 5000 at {bits} bits, per part ({spikes:.0f} spikes per step)",
            "",
            "| part | bytes per step [kB] | flops per step [k] | time at the triad's rate [ms] "
            "| counted |",
            "|---|---|---|---|---|",
        ]
        for part in parts:
            lines.append(
                f"| {part.name} | {part.bytes / 1e3:.1f} | {part.flops / 1e3:.1f} | "
                f"{part.bytes / at * 1e3:.4f} | {part.how} |"
            )
        recorder.add("\n".join(lines) + "\n")
    lines = [
        "### Where the rest of a 5 x 5000 step goes [us per step]",
        "",
        "| | " + " | ".join(f"{d['bits']} bits" for d in details) + " |",
        "|---|" + "---|" * len(details),
        "| the bound above | " + " | ".join(f"{d['bound_us']:.1f}" for d in details) + " |",
    ]
    for name in details[0]["overheads"]:
        cells = " | ".join(f"{d['overheads'][name]:.1f}" for d in details)
        lines.append(f"| {name} | {cells} |")
    recorder.add("\n".join(lines) + "\n")
    recorder.write(args.host)


if __name__ == "__main__":
    main()
