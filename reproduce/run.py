"""Run the paper's protocol for one composed config (or a sweep with -m).

python reproduce/run.py                                  # the paper's default run
python reproduce/run.py -m n_neurons=2500,5000,10000     # a sweep
python reproduce/run.py -m +experiment=fig3_learning_rate
python reproduce/run.py -m +experiment=fig2_ensemble_size hydra/launcher=joblib  # parallel here
python reproduce/run.py -m +experiment=fig2_ensemble_size hydra/launcher=slurm   # on a cluster

Rerunning a command continues its unfinished runs from their checkpoints and skips the
finished ones. A bad config exits with status 2 and one line on stderr.
"""

import sys

from neuroarm.startup import leave_at_ctrl_c

leave_at_ctrl_c()  # until the work begins, Ctrl-C is one line and status 130

import hydra
from omegaconf import DictConfig

from neuroarm.api import write_plots
from neuroarm.cli import SKIPPED, exit_on_config_error, note_skipped, run_app
from neuroarm.recording.lock import RunInProgress
from neuroarm.recording.runner import run
from neuroarm.sweep import multirun, task_overrides


@hydra.main(version_base="1.3", config_path="../conf", config_name="config")
def main(cfg: DictConfig) -> str | None:
    with exit_on_config_error():
        try:
            run(cfg, multirun=multirun(), overrides=task_overrides(), after_run=write_plots)
        except RunInProgress as error:
            if not multirun():
                raise  # one run: one line and status 3
            print(f"neuroarm: skipped: {error}", file=sys.stderr, flush=True)
            note_skipped(task_overrides())
            return SKIPPED  # a sweep goes on with its other points, then exits 3
    return None


if __name__ == "__main__":
    sys.exit(run_app(main))
