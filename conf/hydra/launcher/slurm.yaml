# @package hydra.launcher
# A sweep on a SLURM cluster, one job per run (submitit):
#   python reproduce/run.py -m +experiment=fig2_ensemble_size hydra/launcher=slurm \
#     hydra.launcher.partition=<your partition> hydra.launcher.account=<your account>
# Every key of hydra-submitit-launcher's submitit_slurm can be overridden the same way.
defaults:
  - submitit_slurm

timeout_min: 120        # a paper-scale run takes 5-10 min with the fused backend on 2 cores
cpus_per_task: 2        # the fused kernel uses the CPUs SLURM gives the job (its affinity)
mem_gb: 4               # a 5 x 10000 run needs well under 2 GB
nodes: 1
tasks_per_node: 1
partition: null
account: null
max_num_timeout: 3      # requeue a timed-out or pre-empted job; the run resumes from its checkpoint
array_parallelism: 64   # runs of one sweep at once
