site_name: cpgwalk
site_description: Biped walking with an evolutionary optimized Matsuoka CPG (Park et al.), simulated in rapier3d
docs_dir: docs
# The built-in readthedocs theme: navigation sidebar and search without a theme dependency.
theme:
  name: readthedocs
  navigation_depth: 3
strict: true
exclude_docs: |
  hooks/
  *.rrd
  *.csv
  *.json
  *.npy
validation:
  nav:
    omitted_files: info
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
hooks:
  - docs/hooks/cli_reference.py
  - docs/hooks/results_figures.py
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - attr_list
  - admonition
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: google
            # The stub's classes document pyo3's __new__ arguments in the class docstring, some grouped on one
            # line ("u, v: ..."): griffe cannot match those to a signature, so it would warn on each.
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false
            show_source: false
            show_root_heading: false
            show_root_toc_entry: false
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2
            show_submodules: false
            merge_init_into_class: true
            # Read cpgwalk._core from its stub, never by importing the built extension.
            allow_inspection: false
nav:
  - Home: index.md
  - User guide:
      - Install and test: guide/install.md
      - Walking, the command line, Rerun: guide/walking.md
      - Parameters and units: guide/units.md
      - The Controller: guide/controller.md
      - Gymnasium environments: guide/envs.md
      - Optimization: guide/optimize.md
      - Many cores or a cluster: guide/parallel.md
      - The paper's experiments: guide/experiments.md
  - Command line: cli.md
  - Model and physics:
      - The equations and the leg: model/equations.md
      - The simulated robot: model/robot.md
      - Physics profiles: model/physics.md
      - Speed: model/speed.md
      - The rapier patch: upstream/README.md
  - Results:
      - Overview: results/README.md
      - Fig. 3 (lateral trajectory): results/fig3/summary.md
      - Fig. 3, pushed: results/fig3-push/summary.md
      - Fig. 4 (feedback): results/fig4/summary.md
      - Fig. 4, pushed: results/fig4-push/summary.md
      - Fig. 5 (ky 0 to 400): results/fig5/summary.md
      - Sec. 3.4 (hardware set-up): results/sec34/summary.md
      - Survival curves: results/robustness/summary.md
      - Time to fall (Kaplan-Meier): results/survival/summary.md
      - Pushes by direction and phase: results/pushes/summary.md
      - Phase conditions: results/phases/summary.md
      - Cost of transport: results/transport/summary.md
      - Sim-to-sim (MuJoCo): results/sim2sim/summary.md
      - Sim-to-sim, presets: results/sim2sim/presets/summary.md
      - Sim-to-sim, Fig. 3: results/sim2sim/fig3/summary.md
      - Sim-to-sim, Fig. 4: results/sim2sim/fig4/summary.md
      - Sim-to-sim, optimized gait: results/sim2sim/optimized/summary.md
      - Random search on CPGWalk-v0: results/random-search/README.md
      - Optimizers at equal budgets: results/optimizers/README.md
      - Gaits that transfer: results/transfer/README.md
      - Gaits that transfer, 10 validation episodes: results/transfer-k10/README.md
      - Gaits that transfer, both levers: results/transfer-search-k10/README.md
  - API reference:
      - cpgwalk: api/index.md
      - cpgwalk.sim: api/sim.md
      - cpgwalk.rollout: api/rollout.md
      - cpgwalk.controller: api/controller.md
      - cpgwalk.optimize: api/optimize.md
      - cpgwalk.qea: api/qea.md
      - cpgwalk.oscillator: api/oscillator.md
      - cpgwalk.generator: api/generator.md
      - cpgwalk.feedback: api/feedback.md
      - cpgwalk.ik: api/ik.md
      - cpgwalk.analysis: api/analysis.md
      - cpgwalk.exceptions: api/exceptions.md
      - cpgwalk.parallel: api/parallel.md
      - cpgwalk.envs: api/envs.md
      - cpgwalk.viz: api/viz.md
      - cpgwalk.mujoco: api/mujoco.md
      - cpgwalk.experiments: api/experiments.md
      - cpgwalk.bench: api/bench.md
