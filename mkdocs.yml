# The documentation site: `mkdocs serve` (http://127.0.0.1:8000), `mkdocs build --strict`
# (CI, .ci/run). Install with `pip install -e ".[docs]"`.
site_name: tracked-env
site_description: >-
  Gymnasium environments for handling studies of the CVR(T) skid-steered tracked
  vehicle (Purdy's six-degree-of-freedom model, numba)
docs_dir: docs
site_dir: site

theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - search.highlight
  palette:
    scheme: default
    primary: blue grey

plugins:
  - search

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

# --strict turns every one of these warnings into a failure: a link to a missing page
# or heading, a page left out of the nav, a link that mkdocs cannot resolve.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Overview: index.md
  - Getting started: getting-started.md
  - The environments:
      - Environments: environments.md
      - Actions and steering systems: actions.md
      - Courses and the double lane change: courses.md
      - Observation: observation.md
      - Settings: settings.md
  - Vehicle model:
      - Physics: physics.md
      - Validation against the paper: validation.md
  - Drivers and training:
      - Drivers: drivers.md
      - People at the controls: human.md
      - Training PPO baselines: training.md
  - Studies:
      - Loss-of-control evaluation: eval-loc.md
      - Safe pace (envelope): envelope.md
      - Handling battery: handling.md
      - Beyond one machine (Ray): ray.md
  - Performance: performance.md
  - Project layout and contributing: layout.md
