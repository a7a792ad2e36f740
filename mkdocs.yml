site_name: neuroarm
site_description: A reproduction of Supic & Stewart (ICONS 2022), a Jaco2 arm in MuJoCo learning its load online with a Nengo spiking adaptive controller.
repo_url: ""
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/hooks.py
# the hooks' source is the build's, not a page of the site
exclude_docs: |
  hooks.py
plugins:
  - search
  # the notebook tutorial as a page (its code and prose; it is committed without
  # outputs, which running it makes: tests/test_notebook.py runs it)
  - mkdocs-jupyter:
      execute: false
      include_source: true
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
nav:
  - Home: index.md
  - Tutorials:
      - Getting started: tutorials/getting-started.md
      - A worked example from Python: tutorials/worked-example.md
      - Your first record (a notebook): tutorials/first-record.ipynb
  - How-to guides:
      - Run the protocol from Python: how-to/python-api.md
      - Run sweeps, launchers and SLURM: how-to/sweeps.md
      - Change one thing and rerun: how-to/change-one-thing.md
      - Develop and test: how-to/develop.md
  - Reference:
      - Configuration: reference/configuration.md
      - Run records, resume and divergence: reference/run-records.md
  - Explanation:
      - The paper and our reading of it: explanation/the-paper.md
      - Glossary: explanation/glossary.md
      - Architecture: explanation/architecture.md
      - abr_control, the reference: explanation/abr-control.md
      - Speed and reliability: explanation/speed-and-reliability.md
  - Results:
      - The paper's claims: results/claims.md
      - What else the records show: results/findings.md
      - Does the paper hold?: results/comparison.md
      - Table 1: results/table1.md
      - Learning, transient and geometry: results/learning.md
      - Steps against the reach: results/distance-law.md
      - Why the numbers differ: results/causes.md
      - Ensemble size and PES: results/pes-scaling.md
      - The input map: results/input-map.md
      - The input scaling: results/input-scaling.md
      - Targets against network: results/variance.md
      - The default reading on unseen seeds: results/default-reading.md
      - What makes a target set learn faster: results/target-sets.md
      - Which pre-training helps: results/pretraining.md
      - The readings study: results/readings.md
      - Controllers compared: results/controllers.md
      - 32 bits against 64: results/precision.md
      - The figures: results/figures.md
