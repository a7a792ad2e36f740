"""Run the paper's protocol for one composed config (or a sweep with -m).

python reproduce/run.py                                  # the paper's default run
python reproduce/run.py -m n_neurons=2500,5000,10000     # a sweep
python reproduce/run.py -m +experiment=fig3_learning_rate
"""

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from neuroarm.runner import ConfigError, run


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> None:
    try:
        run(cfg, multirun=HydraConfig.get().mode == RunMode.MULTIRUN)
    except ConfigError as error:
        sys.exit(f"neuroarm: invalid config: {error}")


if __name__ == "__main__":
    main()
