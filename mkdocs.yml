# The wavebuoy documentation site. Build: `mkdocs build --strict` (CI: scripts/ci_docs.sh).
# Pages with <!-- gen:begin NAME --> ... <!-- gen:end NAME --> blocks and the figures in
# docs/figures/ are regenerated from the program by scripts/gen_docs.py (see development.md).
site_name: wavebuoy
site_description: Simulation and design of ocean-wave power buoys with a mechanical power take-off
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
  navigation_depth: 3
  highlightjs: true
  hljs_languages:
    - toml
    - bash
    - python
    - cmake
    - cpp
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
  - attr_list
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - tutorials/index.md
      - "Table 1 and the paper's study": tutorials/table1.md
      - "A site's annual energy (NDBC 41009)": tutorials/site-aep.md
      - "BEM import and the OES sphere": tutorials/bem-oes-sphere.md
      - "WEC-Sim's Controls suite on the sphere": tutorials/controls.md
      - "Hulls on the paper's problem": tutorials/hulls.md
      - "Loads statistics on MHKiT's test data": tutorials/loads.md
      - "Survival and fatigue at a site (NDBC 41009)": tutorials/survival.md
  - "User's guide":
      - "simulate": guide/simulate.md
      - "config and the configuration": guide/config.md
      - "bench, calibrate, validate": guide/bench.md
      - "sweep": guide/sweep.md
      - "optimize and pareto": guide/optimize.md
      - "study paper, study controls": guide/study.md
      - "matrix and aep": guide/matrix.md
      - "hydro": guide/hydro.md
      - "Hulls": guide/hulls.md
      - "hull: meshes and BEM of any hull": guide/hull-command.md
      - "Control": guide/control.md
      - "Controlling the chain drive": guide/control-chain.md
      - "contour, extremes, loads": guide/loads.md
      - "survival, loads --ndbc, extremes from runs": guide/survival.md
      - "report": guide/report.md
      - "Python": guide/python.md
      - "Installing the Python package": guide/python-install.md
      - "The C++ library": guide/library.md
  - Configuration reference: reference/config.md
  - The model: model.md
  - Validation: validation.md
  - Performance: performance.md
  - Reliability: reliability.md
  - Development:
      - development.md
      - "Dependencies and why": dependencies.md
