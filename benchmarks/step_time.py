"""Time one network step and one closed-loop step (run by hand, never in CI).

    python benchmarks/step_time.py                       # 5 x 5000 neurons, as the paper
    python benchmarks/step_time.py --sizes 5x1000 5x5000 1x5000 --steps 2000

For each size: the network alone (``DynamicsAdaptation.step``) and the full closed loop
(OSC + network + load + MuJoCo step) of the default config, after a warm-up, as the
median over repeats of the mean time per step. Run it on an otherwise idle machine:
two processes on the two cores share caches and slow each other 2-3x.
"""

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir

import neuroarm
from neuroarm.adaptation import DynamicsAdaptation
from neuroarm.runner import prepare
from neuroarm.scaling import InputScaling

CONF_DIR = str(Path(__file__).resolve().parents[1] / "conf")


def median_ms_per_step(step, steps: int, repeats: int, warmup: int) -> float:
    for _ in range(warmup):
        step()
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(steps):
            step()
        times.append((time.perf_counter() - started) / steps * 1e3)
    return statistics.median(times)


def network_step(n_ensembles: int, n_neurons: int):
    network = DynamicsAdaptation(10, 5, n_neurons, n_ensembles, learning_rate=5e-5, seed=0)
    scaling = InputScaling(np.zeros(10), np.ones(10))
    rng = np.random.default_rng(0)
    x = scaling(rng.normal(size=5), rng.normal(size=5))
    training = rng.normal(size=5)
    return lambda: network.step(x, training)


def closed_loop_step(n_ensembles: int, n_neurons: int):
    with initialize_config_dir(config_dir=CONF_DIR, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[f"n_neurons={n_neurons}", f"adaptation.n_ensembles={n_ensembles}"],
        )
    prepared = prepare(cfg)
    target = prepared.targets[0]
    return lambda: prepared.loop.step(target)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["5x5000"], help="ENSEMBLESxNEURONS")
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--warmup", type=int, default=200)
    args = parser.parse_args()
    print(f"neuroarm {neuroarm.__version__}; ms per 1 ms step, median of {args.repeats}")
    print(f"{'size':>8} {'network':>9} {'closed loop':>12} {'real-time factor':>17}")
    for size in args.sizes:
        n_ensembles, n_neurons = (int(v) for v in size.split("x"))
        net = median_ms_per_step(
            network_step(n_ensembles, n_neurons), args.steps, args.repeats, args.warmup
        )
        loop = median_ms_per_step(
            closed_loop_step(n_ensembles, n_neurons), args.steps, args.repeats, args.warmup
        )
        print(f"{size:>8} {net:9.3f} {loop:12.3f} {1.0 / loop:16.2f}x")


if __name__ == "__main__":
    main()
