site_name: tailright
site_description: Size a righting tail for a small legged robot (Casarez & Fearing's terrestrial self-righting model).
docs_dir: docs
site_dir: build/docs
strict: true
use_directory_urls: false
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
    - search.highlight
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            extensions:
              - docs/_ext/rst_docstrings.py:RstDocstrings
            show_source: false
            show_root_heading: true
            show_submodules: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details
exclude_docs: |
  _ext/
  _pending/
hooks:
  - docs/_ext/hooks.py
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - tutorials/index.md
      - Reproduce the paper: tutorials/reproduce-the-paper.md
      - Size a motor for your own robot: tutorials/size-a-motor.md
      - Sweep tail length × friction and plot it: tutorials/sweep-and-plot.md
      - Run a sweep on a Dask cluster: tutorials/dask-cluster.md
      - "Monte-Carlo: how likely is a design to right?": tutorials/monte-carlo.md
      - Optimise a design: tutorials/optimize-a-design.md
      - Rank the inputs that decide the righting time: tutorials/sensitivity.md
      - Calibrate your robot: tutorials/calibrate-your-robot.md
  - User guide:
      - guide/index.md
      - Profiles and units: guide/profiles.md
      - Motor catalog: guide/motor-catalog.md
      - Parameter paths and --set: guide/parameters.md
      - Command reference: guide/cli.md
      - "Flight rules: the paper's and the physical maneuver": guide/flight-rules.md
      - Terrain, legs and tail pivot: guide/terrain.md
      - "Tail drive: motor, battery, controllers": guide/drive.md
      - Quasi-static, aerial and compare: guide/quasi-static-aerial.md
      - Motor sizing: guide/motor-sizing.md
      - Sweep spec reference: guide/sweep-spec.md
      - Running sweeps: guide/running-sweeps.md
      - Optimisation: guide/optimization.md
      - "Calibration: fit the unknowns to measurements": guide/calibration.md
      - The robot in 3D on MuJoCo: guide/3d.md
      - Global sensitivity: guide/sensitivity.md
      - Outputs: guide/outputs.md
      - Plots and animation: guide/plots.md
      - Reproduction report: guide/reproduction.md
      - Python library: guide/library.md
  - Model:
      - Equations and conventions: model/index.md
      - Quasi-static and aerial models: model/quasi-static-aerial.md
      - The solver: model/solver.md
      - Against the paper: model/validation.md
      - The reproduction report: report/index.md
  - Performance: performance.md
  - Development: development.md
  - Changelog: changelog.md
  - Development history: history.md
  - API reference:
      - api/index.md
      - tailright: api/tailright.md
      - tailright.profiles: api/profiles.md
      - tailright.physics: api/physics.md
      - tailright.sweep: api/sweep.md
      - tailright.design: api/design.md
      - tailright.calibration: api/calibration.md
      - tailright.threed: api/threed.md
      - Figures, reports, trajectories: api/output.md
      - tailright.cli: api/cli.md
