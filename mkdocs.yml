# The stratgraph documentation site: `mkdocs serve` to read it locally,
# `mkdocs build --strict` in CI (tests/docs/test_docs_site.py). Pages live in docs/.
site_name: stratgraph
site_description: Manipulation strategies as strategy graphs — a language, a TDCSP compiler, a TDCSP-RRT planner, verification and learning from demonstrations
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.footer
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      toggle: {icon: material/brightness-7, name: Dark mode}
    - scheme: slate
      toggle: {icon: material/brightness-4, name: Light mode}

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details

validation:
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Language:
      - Language reference: language.md
      - Knowledge base and model: kb.md
      - Regions: regions.md
      - Temporal engine: temporal.md
      - Editor support: editor.md
  - Robots and planning:
      - Robots and scenes: robots.md
      - Planning: planning.md
      - Verify and export: verify.md
      - Learning from demonstrations: learning.md
      - Executing in MuJoCo: execute.md
  - Reference:
      - Command line: cli.md
      - File formats: formats.md
      - Python pipeline: pipeline.md
      - Limits on input: limits.md
  - Benchmarks:
      - Table II and OMPL: bench/index.md
      - Temporal solver: bench/temporal.md
      - Language front end: bench/lang_compile.md
      - Learning evaluation: bench/learning_eval.md
      - Start-up: bench/startup.md
      - Generated problem families: bench/families.md
      - Row C in MuJoCo: bench/simulate.md
      - Scenes with many obstacles: bench/obstacles.md
      - Where the planner's time goes: bench/profile.md
      - Clusters, resume and library CI: cluster.md
  - Development:
      - Architecture: architecture.md
      - Development: development.md
