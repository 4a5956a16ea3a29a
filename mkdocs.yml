site_name: eacorl
site_description: RL-based robot co-design on MuJoCo (EA-CoRL)
docs_dir: docs
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
# A broken link or anchor fails the strict build.
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: google
            show_root_heading: true
            show_source: false
            members_order: source
            separate_signature: true
            show_signature_annotations: true
            merge_init_into_class: true
            filters: ["!^_"]
# docs/hooks/reference.py fills the reference pages from the code (eacorl.devtools.reference) at build time.
hooks:
  - docs/hooks/reference.py
  - docs/hooks/changelog.py  # the Changelog page is CHANGELOG.md
watch: [src/eacorl, CHANGELOG.md]  # `mkdocs serve` rebuilds the reference and changelog when they change
exclude_docs: |
  hooks/
# The studies' READMEs and reports are reached from the Results page, not listed in the nav.
not_in_nav: |
  results/
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - The method: concepts/method.md
      - Design space and laws: concepts/design-space.md
      - Actuator models: concepts/actuators.md
      - Fitness definitions: concepts/fitness.md
      - Co-design methods: concepts/methods.md
      - Outer-loop optimizers: concepts/optimizers.md
      - Catalogs and costs: concepts/catalogs-and-costs.md
      - Physics backends: concepts/backends.md
      - The shipped tasks: concepts/tasks.md
  - How-to guides:
      - Your own robot and task: howto/your-own-task.md
      - Catalogs and Pareto fronts: howto/catalogs-pareto.md
      - Benchmarks and statistics: howto/benchmarks.md
      - Ray and clusters: howto/ray.md
      - GPUs: howto/gpu.md
      - Playing and watching a policy: howto/play.md
  - Reference:
      - Command line: reference/cli.md
      - Configuration: reference/config.md
      - Design maps: reference/design-map.md
      - Run folders: reference/run-folder.md
      - Python API: reference/api.md
      - Extension points: reference/extension-points.md
  - Results: studies.md
  - Changelog: changelog.md
