#!/bin/bash
# Issue 13, item 5: Table II and the OMPL suite before (570b235^) and after (ffda781^) the
# architecture change, same problems and same checks: TDCSP-RRT only, seeds 0-9, three
# alternating sittings, median CPU s per row (docs/bench/profile.md).
# Usage: bash benchmarks/architecture_sittings.sh [OUT_DIR]   (from the repository's root)
set -euo pipefail
ROOT=$(pwd); OUT=${1:-/tmp/architecture_sittings}; PY=${PY:-$ROOT/.venv/bin/python}
EXPS="A B D1 D2.1 D2.2 D2.3 D3 panda-box panda-plane panda-line panda-orientation A-tilt A-erect"
rm -rf "$OUT"; mkdir -p "$OUT"
git worktree add -f --detach "$OUT/before" 570b235^ -q
git worktree add -f --detach "$OUT/refactored" ffda781^ -q
for t in "$OUT/before" "$OUT/refactored"; do
  sed -i 's/^planners: .*/planners: [tdcsp-rrt]/' "$t"/examples/experiments/*.yaml
done
# the old planner's built-in gate off (the refactored bench plans without one): a measurement only
sed -i 's/^from stratgraph_cli.planning.acceptance import refutation$/def refutation(*args, **kwargs):\n    return None/' \
  "$OUT/before/stratgraph_cli/planning/planner.py"
for sit in 1 2 3; do
  for side in before refactored; do
    mkdir -p "$OUT/$side$sit"
    if [ $side = before ]; then args="--json $OUT/$side$sit/out.json"; else args="-q -o $OUT/$side$sit/out.json"; fi
    (cd "$OUT/$side$sit" && PYTHONPATH="$OUT/$side" "$PY" -m stratgraph_cli bench $EXPS --runs 10 $args > log 2>&1)
    echo "$side$sit done $(date -u +%T), load $(cut -d' ' -f1 /proc/loadavg)"
  done
done
"$PY" - "$OUT" <<'PYEOF'
import collections, glob, json, statistics as st, sys
out = sys.argv[1]
def runs(d):
    try:
        return json.load(open(d + "/out.json"))["runs"]
    except (OSError, ValueError):
        return [json.loads(line)["run"] for line in open(d + "/out.jsonl") if '"type":"run"' in line]
medians = collections.defaultdict(lambda: collections.defaultdict(list))
for d in sorted(glob.glob(out + "/*[0-9]")):
    side = d.rsplit("/", 1)[1].rstrip("0123456789")
    by = collections.defaultdict(list)
    for r in runs(d):
        by[r["experiment"]].append(r["cpu_time"])
    for e, cpu in by.items():
        medians[e][side].append(st.median(cpu))
print("| row | before s | refactored s | refactored / before |\n|---|---|---|---|")
for e, m in medians.items():
    b, a = st.median(m["before"]), st.median(m["refactored"])
    print(f"| {e} | {b:.3f} | {a:.3f} | {a / b:.2f} |")
PYEOF
git worktree remove --force "$OUT/before"; git worktree remove --force "$OUT/refactored"
