#!/usr/bin/env bash
# The diagnostic ladder of the learner (docs/learning.md): each rung a command and a number, so a
# regression shows where it starts. Rungs 2, 4 and 5 read a main-job run directory's models and
# evaluate them on the VALIDATION split (the test split is the main job's report); rung 1 trains its
# own single-demo policies; rung 3 trains goal-conditioned BC on the run's expert TRAINING demos
# (relabelled windows, as on play; selected and measured on the validation split).
#
#   benchmarks/ladder.sh RUN_DIR [OUT]     e.g. benchmarks/ladder.sh runs/main
#
# Prints one line per rung: what it measures, the figure, the target.
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:?usage: benchmarks/ladder.sh RUN_DIR [OUT]}
out=${2:-$run/ladder}
B=build
mkdir -p "$out"
for f in "$run/expert.h5" "$run/models/bc_s1" "$run/models/gcbc_s1" "$run/models/lmp_s1" "$run/models/mtbc_s1"; do
  [ -e "$f" ] || { echo "ladder.sh: error: $f: missing (run scripts/main_job.sh first)" >&2; exit 2; }
done
# Rung 1: a policy trained on one demo replays it from its own start (sampled actions, 10 seeds).
[ -f "$out/one.h5" ] || $B/pg-collect expert --demos 1 --val 0 --test 0 --seed 3 --threads 2 --out "$out/one.h5" > /dev/null
three=push_green,open_drawer,grasp_lift
[ -f "$out/bc_one/done" ] || { rm -rf "$out/bc_one"; $B/pg-train --method bc --data "$out/one.h5" --tasks $three --steps 1500 \
    --threads 2 --checkpoint-every 0 --out "$out/bc_one" > /dev/null 2>&1 && touch "$out/bc_one/done"; }
# The bc directory holds three tasks: evaluate them on the train split (their one demo), 10 seeds.
for s in $(seq 0 9); do
  [ -f "$out/one_eval_$s/results.md" ] || $B/pg-eval --models "$out/bc_one" --tasks "$out/one.h5" --split train --only $three \
      --seed $s --threads 2 --out "$out/one_eval_$s" > /dev/null
done
pct() { sed -n "s/^| $2 | \([0-9.]*\) |.*/\1/p" "$1" | head -1; }
for t in ${three//,/ }; do
  n=0; for s in $(seq 0 9); do v=$(pct "$out/one_eval_$s/results.md" "$t"); [ "$v" = "100.0" ] && n=$((n + 1)); done
  echo "rung 1  single-demo BC replays its demo ($t): $n/10 (target 10/10)"
done
# Rung 3: Play-GCBC's learner on the expert demos instead of play (the expert file relabelled as
# kind "play" with h5py and sealed again by pg-import; its train mask only is trained on). Tells the
# goal-conditioned learner's capacity apart from what the play data covers.
if [ ! -f "$out/gcbc_expert/done" ]; then
  /usr/bin/python3 -c "import h5py, shutil, sys; shutil.copyfile(sys.argv[1], sys.argv[2]); f = h5py.File(sys.argv[2], 'r+'); f['data'].attrs['kind'] = 'play'; f.close()" \
      "$run/expert.h5" "$out/expert_raw.h5"
  rm -f "$out/expert_as_play.h5"; $B/pg-import "$out/expert_raw.h5" --out "$out/expert_as_play.h5" > /dev/null
  rm -rf "$out/gcbc_expert"
  $B/pg-train --method gcbc --data "$out/expert_as_play.h5" --steps 5000 --seed 1 --threads 2 --checkpoint-every 0 \
      --val-data "$run/expert.h5" --val-every 2500 --val-per-task 10 --out "$out/gcbc_expert" > /dev/null 2>&1
  touch "$out/gcbc_expert/done"
fi
r3=$(python3 -c "import json, sys; print('%.1f' % (100 * json.load(open(sys.argv[1]))['val_success']))" "$out/gcbc_expert/best/score.json")
echo "rung 3  goal-conditioned BC on the expert demos, val split: $r3% (target >= 85)"
# Rungs 2, 4, 5: the run's models on the validation split.
[ -f "$out/val/results.md" ] || $B/pg-eval --models "$run/models/bc_s1" "$run/models/gcbc_s1" "$run/models/lmp_s1" \
    "$run/models/mtbc_s1" --tasks "$run/expert.h5" --split val --threads 2 --out "$out/val" > /dev/null
mean() { awk -F, -v m="$1" 'NR > 1 && $1 == m && $5 == 0 {printf "%.1f", 100 * $8; exit}' "$out/val/summary.csv"; }
echo "rung 2  per-task BC, val split: $(mean bc)% (target >= 90, every task >= 70)"
echo "rung 4  Play-GCBC, val split: $(mean gcbc)% (target >= 77.9)"
echo "rung 5  Play-LMP, val split: $(mean lmp)% (target >= 85.5, above GCBC); Multitask BC $(mean mtbc)% (target >= 66.2)"
echo "per task: $out/val/results.md"
