#!/bin/sh
# Regenerate the diagrams kept in docs/ from the strategy library (needs Graphviz's dot).
#   tools/render_docs.sh            # writes docs/pour_in.svg
set -eu
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
"$PYTHON" -m stratgraph_cli render library/strategies/pour_in.sg -n PourIn --layout tb -o docs/pour_in.svg
