"""Write every figure, Table 1, the comparison and the readings report into paper_figures/.

python analysis/make_figures.py                        # from results/
python analysis/make_figures.py results_root=elsewhere n_resamples=2000
python analysis/make_figures.py outputs=[readings]           # the readings report alone, from runs/
python analysis/make_figures.py outputs=[controllers]        # the controller comparison alone
python analysis/make_figures.py jobs=1                       # one study at a time (default 2)
"""

import logging
import sys

from neuroarm.startup import leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

import hydra
from omegaconf import DictConfig

from neuroarm.cli import EXIT_DAMAGED_RECORD, EXIT_INVALID_CONFIG, run_app
from neuroarm.recording.damage import damage_line, damaged_records
from neuroarm.studies.common.experiments import DuplicateRuns
from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.paper.outputs import NoRuns
from neuroarm.studies.registry import build

log = logging.getLogger(__name__)


@hydra.main(version_base="1.3", config_path="../conf", config_name="analysis")
def main(cfg: DictConfig) -> None:
    try:
        settings = AnalysisSettings.from_config(cfg)
    except ValueError as error:
        print(f"neuroarm: invalid analysis config: {error}", file=sys.stderr)
        sys.exit(EXIT_INVALID_CONFIG)
    roots = dict.fromkeys(
        [settings.results_root, settings.readings.results_root, settings.controllers.results_root]
    )
    # a root of None: that study is not written
    damaged = [found for root in roots if root is not None for found in damaged_records(root)]
    if damaged and not settings.skip_damaged:
        print(f"neuroarm: {damage_line(damaged)}", file=sys.stderr)
        sys.exit(EXIT_DAMAGED_RECORD)
    try:
        written = build(settings)
    except (NoRuns, DuplicateRuns) as error:
        sys.exit(f"neuroarm: {error}")
    log.info("wrote %d files to %s", len(written), settings.out_dir)


if __name__ == "__main__":
    sys.exit(run_app(main, writes="out_dir"))
