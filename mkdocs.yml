# The documentation site: sources in docs/, built with `.venv/bin/mkdocs build --strict` (CI does;
# broken links and missing pages fail it) into site/, or served with `.venv/bin/mkdocs serve`.
site_name: mpl
site_description: Meta-policy learning over plan ensembles for robust articulated-object manipulation
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  gen_results.py
  griffe_roles.py
# Strict mode fails on each of these: a page left out of the nav, a link to a missing page or heading.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Configuration: configuration.md
  - The method: method.md
  - Skills:
      - skills/index.md
      - Closing a door: skills/door-close.md
      - Closing a drawer: skills/drawer-close.md
      - Opening a door: skills/door-open.md
      - Closing a sliding door: skills/slide-close.md
      - "Grasping: opening by a handle": skills/grasping.md
      - Contact modes: skills/modes.md
  - Objects:
      - objects.md
      - The object zoo: objects/zoo.md
  - Simulators and transfer: simulators.md
  - Sensors and F3: sensors.md
  - Pipelines: pipelines.md
  - Baselines: baselines.md
  - Gymnasium environments: gym.md
  - Tracking and the registry: tracking.md
  - Recordings: recordings.md
  - Sweeps and scaling out: scaling.md
  - Reliability: reliability.md
  - Adding a plugin: plugins.md
  - Benchmarks: benchmarks.md
  - Development: development.md
  - Results:
      - results/index.md
      - Paper, closing a door: results/paper-door-close.md
      - Paper, closing a drawer: results/paper-drawer-close.md
      - Paper, opening a door: results/paper-door-open.md
      - Paper, opening a drawer by its handle: results/paper-drawer-open.md
      - Paper, opening a door by its handle: results/paper-door-open-grasp.md
      - Baselines, opening a drawer by its handle: results/baselines-drawer-open.md
      - Baselines, opening a door by its handle: results/baselines-door-open-grasp.md
      - "Depth images (F3), opening a drawer by its handle": results/images-drawer-open.md
      - "Depth images (F3), opening a door by its handle": results/images-door-open-grasp.md
      - "Contact modes, opening a door": results/modes-door-open.md
      - "Contact modes, closing a drawer": results/modes-drawer-close.md
      - The method on each zoo object, in every simulator: results/objects-zoo.md
      - Ablation in MuJoCo: results/ablation-mujoco.md
      - Ablation in PyBullet: results/ablation-pybullet.md
  - API reference:
      - Interfaces: api/interfaces.md
      - Plugin base classes: api/plugins.md
      - Helpers: api/helpers.md

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]            # griffe reads the source statically: nothing is imported
          options:
            extensions: [docs/griffe_roles.py:SphinxRoles]
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            docstring_style: sphinx
            separate_signature: true
            show_signature_annotations: true
            filters: ["!^_"]

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details
