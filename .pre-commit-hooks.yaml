# pre-commit hooks of stratgraph: check strategy files and knowledge-base objects, and
# keep strategy files in the canonical layout. Use from another repository with
#   - repo: <this repository>
#     rev: <a tag>
#     hooks:
#       - id: stratgraph-check
#       - id: stratgraph-fmt
- id: stratgraph-check
  name: stratgraph check
  description: Report every error of .sg strategy files and object YAML (exit 1 on errors).
  entry: stratgraph check
  language: python
  files: (\.sg|(^|/)objects/[^/]+\.ya?ml)$
  require_serial: true
- id: stratgraph-fmt
  name: stratgraph fmt --check
  description: Fail when a .sg file is not in the canonical layout (run `stratgraph fmt` to fix).
  entry: stratgraph fmt --check
  language: python
  files: \.sg$
