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
hooks:
  - docs/_ext/hooks.py
nav:
  - Home: index.md
  - API reference:
      - api/index.md
      - tailright: api/tailright.md
      - tailright.profiles: api/profiles.md
      - tailright.physics: api/physics.md
      - tailright.sweep: api/sweep.md
      - tailright.design: api/design.md
      - Figures, reports, trajectories: api/output.md
      - tailright.cli: api/cli.md
