# neuroarm: the everyday commands. `make help` lists them.
PYTHON ?= python
SEEDS ?= 0
# extra overrides for every run, e.g. ARGS="task.dwell_steps=50"
ARGS ?=
# how make reproduce runs its grid: two one-thread runs side by side, which give more runs
# per hour on two cores than one run on both (benchmarks/results/lanes*.md times whole
# default runs both ways; busy_machine*.md the steps);
# PARALLEL= runs one at a time
PARALLEL ?= hydra/launcher=joblib hydra.launcher.n_jobs=2 adaptation.threads=1
# which reading of the paper's silent choices (conf/reading/), e.g. READING=kv10
READING ?= best_fit
# where runs are written and read: runs/ is committed (tasks.parquet, config.yaml and
# metadata.json of each run; .gitignore keeps the rest out), so finished runs are reused
RESULTS ?= runs
# the readings study's stages, each one sweep; records go to runs/ (committed)
READINGS_STAGES = readings_screen readings_ofat readings_confirm
EXPERIMENTS = fig2_ensemble_size fig3_learning_rate fig4_target_count fig5_training_variants
# the same grid at reduced scale: 5 training cycles and 50 test tasks per run
QUICK = profile=quick task.train_cycles=5 task.n_test_tasks=50

# the input-map rule's runs (src/neuroarm/studies/input_map/input_map_rule.md): sct at the default
# condition and Table 1's 5 and 9 targets, seeds 0-2, both readings, seed by seed
MAP_SEEDS ?= 0 1 2

# the claims study's runs (src/neuroarm/studies/default_reading/default_reading_rule.md, prediction_rule.md,
# variance_rule.md), both readings; resumable, finished runs skipped. They are made on the
# default input (joint_range); CLAIM_SCALING=calibrate makes the earlier, clipped ones.
CLAIM_SCALING ?= joint_range
CLAIM_RUN = $(PYTHON) reproduce/run.py -m "results_root=$(RESULTS)" record.plots=false arm.input_scaling.mode=$(CLAIM_SCALING) $(ARGS)

# the causes study's runs (src/neuroarm/studies/causes/causes_rule.md), seed by seed; each line
# sweeps the three target regions and both input scalings (conf/experiment/causes.yaml)
CAUSES_SEEDS ?= 200 201 202
CAUSE_RUN = $(PYTHON) reproduce/run.py -m +experiment=causes "results_root=$(RESULTS)" $(PARALLEL) $(ARGS)
TEN_SEEDS = 3,4,5,6,7,8,9

.PHONY: figures-check verify-sample causes pes-scaling ten-seeds lock verify target-sets pretraining claims docs mutation input-map-effect help setup test test-fast lint format smoke smoke-sweep summary figures reproduce \
	reproduce-quick load-sensitivity load-sensitivity-quick readings

help:
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/'

setup: ## install the locked versions, then neuroarm itself, into the current Python
	$(PYTHON) -m pip install --require-hashes -r requirements.lock
	$(PYTHON) -m pip install --no-deps -e .

lock: ## rewrite requirements.lock from pyproject.toml, keeping every pin it holds (UPGRADE=pkg moves one)
	$(PYTHON) -m piptools compile --quiet --generate-hashes --extra dev --strip-extras \
		--no-emit-index-url --no-emit-find-links --allow-unsafe \
		$(if $(UPGRADE),--upgrade-package $(UPGRADE)) --output-file requirements.lock pyproject.toml

test: ## run the whole test suite (what CI runs)
	$(PYTHON) -m pytest

test-fast: ## the tests without the closed-loop learning run
	$(PYTHON) -m pytest -m "not learning"

lint: ## check formatting and lint rules
	ruff format --check . && ruff check .

format: ## format and fix what ruff can
	ruff format . && ruff check --fix .

smoke: ## the full pipeline at tiny scale, seconds
	$(PYTHON) reproduce/run.py +experiment=smoke

smoke-sweep: ## a two-point sweep at tiny scale
	$(PYTHON) reproduce/run.py -m +experiment=smoke n_neurons=100,200

verify: ## rerun a committed record and compare it (RUN=runs/<experiment>/<run>; src/neuroarm/data/verify_rule.md)
	@$(PYTHON) analysis/verify.py "$(RUN)" --log runs/verifications.csv || { status=$$?; \
	  echo "make verify: analysis/verify.py exited $$status (0 same, 1 differ, 4 unreadable, 7 not comparable)" >&2; \
	  exit $$status; }

verify-sample: ## rerun the smallest record of every experiment in runs/ and compare each (logged like make verify)
	$(PYTHON) analysis/verify_sample.py runs --log runs/verifications.csv

figures-check: ## say, in seconds and without running a study, whether every file under paper_figures/ is what make figures would write now
	$(PYTHON) analysis/check_figures.py paper_figures

summary: ## per-run, per-phase summary of every stored run
	$(PYTHON) analysis/summarize.py "$(RESULTS)"

figures: ## every figure, Table 1 and the comparison report from the stored runs, then the docs' numbers; only the stale studies are written (ALL=1: every one; OUTPUTS=paper,causes: those studies only; JOBS=1: one at a time)
	$(PYTHON) analysis/make_figures.py "results_root=$(RESULTS)" $(if $(OUTPUTS),"outputs=[$(OUTPUTS)]") $(if $(JOBS),jobs=$(JOBS)) $(if $(ALL),only_stale=false)
	$(PYTHON) analysis/run_index.py "$(RESULTS)"
	$(PYTHON) analysis/update_blocks.py

docs: ## the docs site into site/ (strict: any warning fails)
	NO_MKDOCS_2_WARNING=1 $(PYTHON) -m mkdocs build --strict --site-dir site

reproduce: ## every experiment of the paper at full scale (SEEDS=0,1,2 for more), then figures
	for experiment in $(EXPERIMENTS); do \
		$(PYTHON) reproduce/run.py -m +experiment=$$experiment seed=$(SEEDS) reading=$(READING) "results_root=$(RESULTS)" $(PARALLEL) $(ARGS) || exit 1; \
	done
	$(MAKE) figures

reproduce-quick: ## the same grid at reduced scale (minutes), then figures
	for experiment in $(EXPERIMENTS); do \
		$(PYTHON) reproduce/run.py -m +experiment=$$experiment seed=$(SEEDS) reading=$(READING) "results_root=$(RESULTS)" $(QUICK) $(ARGS) || exit 1; \
	done
	$(MAKE) figures

load-sensitivity: ## Fig 3's and Fig 5 A's conditions under point_mass beside extra_gravity
	$(PYTHON) reproduce/run.py -m +experiment=load_sensitivity seed=$(SEEDS) "results_root=$(RESULTS)" $(PARALLEL) $(ARGS)
	$(MAKE) figures

load-sensitivity-quick: ## the load sensitivity at reduced scale
	$(PYTHON) reproduce/run.py -m +experiment=load_sensitivity seed=$(SEEDS) "results_root=$(RESULTS)" $(QUICK) $(ARGS)
	$(MAKE) figures

readings: ## the readings study: every stage (resumable, finished runs skipped), then figures
	for stage in $(READINGS_STAGES); do \
		$(PYTHON) reproduce/run.py -m +experiment=$$stage results_root=runs record.plots=false $(ARGS) || exit 1; \
	done
	$(MAKE) figures

input-map-effect: ## the input-map rule's 18 runs (resumable, finished runs skipped), then figures
	for seed in $(MAP_SEEDS); do for reading in best_fit spec; do \
		$(PYTHON) reproduce/run.py -m +experiment=fig2_ensemble_size n_neurons=5000 seed=$$seed reading=$$reading "results_root=$(RESULTS)" record.plots=false $(ARGS) || exit 1; \
		$(PYTHON) reproduce/run.py -m +experiment=fig4_target_count n_targets=5,9 seed=$$seed reading=$$reading "results_root=$(RESULTS)" record.plots=false $(ARGS) || exit 1; \
	done; done
	$(MAKE) figures

# mutmut copies the tree into mutants/ and mutates it there: mutants/src must come before
# the editable install on the path, or the tests would import the unmutated package
# MUTANTS: mutant-name globs to run only those, e.g. MUTANTS='neuroarm.studies.target_sets.measure*'
mutation: ## mutation testing of the rule modules, surviving mutants per module (hours of a core; not in CI)
	$(PYTHON) -m pip install --quiet -e ".[mutation]"
	mkdir -p mutants/src  # on the path from the start: Python caches a missing entry as empty
	PYTHONPATH=$(CURDIR)/mutants/src mutmut run --max-children 2 $(MUTANTS) || true
	PYTHONPATH=$(CURDIR)/mutants/src mutmut results \
		| sed -n 's/^ *neuroarm\.analysis\.\([a-z_]*\)\..*: survived$$/\1/p' | sort | uniq -c

claims: ## the claims study's runs: seeds 3-9, Table 1's other rows at 3-5, variance components
	for reading in best_fit spec; do \
		$(CLAIM_RUN) +experiment=fig2_ensemble_size n_neurons=2500,5000 seed=3,4,5,6,7,8,9 reading=$$reading || exit 1; \
		$(CLAIM_RUN) +experiment=fig4_target_count n_targets=5,9 seed=3,4,5,6,7,8,9 reading=$$reading || exit 1; \
		$(CLAIM_RUN) +experiment=fig4_target_count n_targets=4,6,7,8 seed=3,4,5 reading=$$reading || exit 1; \
		$(CLAIM_RUN) +experiment=fig2_ensemble_size n_neurons=5000 task.target_seed=0 seed=0,1,2,3,4,5,6,7,8,9 reading=$$reading experiment_name=variance_components || exit 1; \
		$(CLAIM_RUN) +experiment=fig2_ensemble_size n_neurons=5000 seed=0 task.target_seed=0,1,2,3,4,5,6,7,8,9 reading=$$reading experiment_name=variance_components || exit 1; \
	done

causes: ## the causes study's 234 runs (causes_rule.md; resumable, finished runs skipped), then figures
	for seed in $(CAUSES_SEEDS); do \
		$(CAUSE_RUN) seed=$$seed task.dwell_steps=0,50 n_targets=6,9 || exit 1; \
		$(CAUSE_RUN) seed=$$seed task.dwell_steps=0,50 n_neurons=2500,5000 || exit 1; \
		$(CAUSE_RUN) seed=$$seed task.dwell_steps=0,50 learning_rate=1e-3,1e-5 || exit 1; \
		$(CAUSE_RUN) seed=$$seed task.dwell_steps=0 n_neurons=10000 || exit 1; \
	done
	$(MAKE) figures

pes-scaling: ## the PES-scaling side test's 30 runs and its 20 comparison runs (pes_scaling_rule.md, pes_scaling_same_code_rule.md; resumable), then figures
	$(PYTHON) reproduce/run.py -m +experiment=pes_scaling seed=0,1,2,3,4,5,6,7,8,9 "results_root=$(RESULTS)" $(PARALLEL) $(ARGS)
	$(PYTHON) reproduce/run.py -m +experiment=pes_scaling_nengo seed=0,1,2,3,4,5,6,7,8,9 "results_root=$(RESULTS)" $(PARALLEL) $(ARGS)
	$(MAKE) figures

ten-seeds: ## Figs 3 and 5 at seeds 3-9 under the default reading (ten_seeds_rule.md; resumable; lr 5e-5 and Fig 5 D reuse Fig 2's records), then figures
	$(PYTHON) reproduce/run.py -m +experiment=fig3_learning_rate learning_rate=1e-3,1e-4,1e-5 seed=$(TEN_SEEDS) "results_root=$(RESULTS)" record.plots=false $(PARALLEL) $(ARGS)
	$(PYTHON) reproduce/run.py -m +experiment=fig5_training_variants task=no_learning,frozen_test,test_only seed=$(TEN_SEEDS) "results_root=$(RESULTS)" record.plots=false $(PARALLEL) $(ARGS)
	$(PYTHON) reproduce/run.py -m +experiment=fig3_learning_rate learning_rate=5e-5 seed=$(TEN_SEEDS) "results_root=$(RESULTS)" record.plots=false $(ARGS)
	$(PYTHON) reproduce/run.py -m +experiment=fig5_training_variants task=paper seed=$(TEN_SEEDS) "results_root=$(RESULTS)" record.plots=false $(ARGS)
	$(MAKE) figures

target-sets: ## the target-set study's 150 runs (target_sets_rule.md; resumable), then figures
	$(PYTHON) reproduce/run.py -m +experiment=target_sets "results_root=$(RESULTS)" record.plots=false $(ARGS)
	$(MAKE) figures

pretraining: ## the pre-training study's 50 runs (pretraining_rule.md; resumable), then figures
	$(PYTHON) reproduce/run.py -m +experiment=pretraining "results_root=$(RESULTS)" record.plots=false $(ARGS)
	$(MAKE) figures
