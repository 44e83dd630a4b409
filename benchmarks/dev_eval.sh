#!/usr/bin/env bash
# A larger tuning split: 40 validation instances per task (720 rollouts per model, about +-3.3
# points at 75%), from an expert set collected with a seed of its own (16001), so that choices
# between learner settings are not made inside the +-6 points of the main job's 10-per-task val
# split. The test split is not touched. The set is collected once (about 30 s on two threads).
#
#   benchmarks/dev_eval.sh OUT MODEL_DIR...     e.g. benchmarks/dev_eval.sh runs/dev/lmp runs/mj14/models/lmp_s1
#
# Prints one line per model (success over the 720 rollouts) and a per-task table; the records are
# in OUT (pg-eval's files). DEV_SET=path overrides where the set is kept (default runs/dev40.h5).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: benchmarks/dev_eval.sh OUT MODEL_DIR...}
shift
[ $# -ge 1 ] || { echo "dev_eval.sh: error: no model directories given" >&2; exit 2; }
B=build
dev=${DEV_SET:-runs/dev40.h5}
for m in "$@"; do
  [ -f "$m/config.json" ] || { echo "dev_eval.sh: error: $m: no config.json (not a pg-train --out directory)" >&2; exit 2; }
done
if [ ! -f "$dev" ]; then
  mkdir -p "$(dirname "$dev")"
  $B/pg-collect expert --demos 0 --val 40 --test 0 --seed 16001 --threads 2 --out "$dev" > /dev/null
fi
$B/pg-eval --models "$@" --tasks "$dev" --split val --threads 2 --stop-on-success --out "$out" > "$out.log" 2>&1 ||
  { echo "dev_eval.sh: error: pg-eval failed (log: $out.log)" >&2; exit 1; }
/usr/bin/python3 - "$out/records.csv" <<'EOF'
import csv, collections, sys
rows = list(csv.DictReader(open(sys.argv[1])))
models = list(dict.fromkeys(r["model"] for r in rows))
tasks = list(dict.fromkeys(r["task"] for r in rows))
s = collections.defaultdict(list)
for r in rows:
    s[r["model"], r["task"]].append(int(r["success"]))
    s[r["model"], None].append(int(r["success"]))
for m in models:
    v = s[m, None]
    print(f"{m}: {100 * sum(v) / len(v):.1f}% of {len(v)} dev rollouts")
print(f"{'task':18s}" + "".join(f" {i:>6d}" for i in range(1, len(models) + 1)))
for t in tasks:
    print(f"{t:18s}" + "".join(f" {100 * sum(s[m, t]) / len(s[m, t]):6.1f}" for m in models))
EOF
