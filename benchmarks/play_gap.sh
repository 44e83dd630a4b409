#!/usr/bin/env bash
# Where Play-GCBC's gap to goal-conditioned BC on expert demos comes from (docs/learning.md, "The
# play gap"): the same learner (GCBC defaults, 10k updates, seed 1, one thread) trained on five
# datasets, each validated closed loop on RUN_DIR's expert val split (5 instances per task):
#   expert25  25 expert demos per task (another seed), relabelled as play: narrow starts, one task per episode
#   chained   60 min of the operator playing only the experts' task plans, chained (--op-expert-share 1)
#   play      60 min of default play (the main job's data: --op-expert-share 0.5 --op-pace 1.6)
#   pace16    60 min of the operator's own repertoire at the experts' pace (--op-expert-share 0 --op-pace 1.6)
#   operator  60 min of the operator's own repertoire at its own pace (--op-expert-share 0 --op-pace 1:
#             the default play before 2026-12-18)
# Two trainings run side by side (about 25 minutes on 2 idle cores).
#
#   benchmarks/play_gap.sh RUN_DIR [OUT]     e.g. benchmarks/play_gap.sh runs/main
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:?usage: benchmarks/play_gap.sh RUN_DIR [OUT]}
out=${2:-$run/play_gap}
B=build
[ -f "$run/expert.h5" ] || { echo "play_gap.sh: error: $run/expert.h5: missing (run scripts/main_job.sh first)" >&2; exit 2; }
mkdir -p "$out"
data() {  # name: make OUT/name.h5
  local f="$out/$1.h5"
  [ -f "$f" ] && return 0
  case "$1" in
    expert25)
      $B/pg-collect expert --demos 25 --val 0 --test 0 --seed 7 --threads 1 --out "$out/expert25_raw.h5" > /dev/null
      /usr/bin/python3 -c "import h5py, sys; f = h5py.File(sys.argv[1], 'r+'); f['data'].attrs['kind'] = 'play'; f.close()" "$out/expert25_raw.h5"
      $B/pg-import "$out/expert25_raw.h5" --out "$f" > /dev/null
      rm -f "$out/expert25_raw.h5" ;;
    chained) $B/pg-collect play --minutes 60 --seed 1 --threads 1 --op-expert-share 1 --out "$f" > /dev/null ;;
    play) $B/pg-collect play --minutes 60 --seed 1 --threads 1 --out "$f" > /dev/null ;;
    pace16) $B/pg-collect play --minutes 60 --seed 1 --threads 1 --op-expert-share 0 --op-pace 1.6 --out "$f" > /dev/null ;;
    operator) $B/pg-collect play --minutes 60 --seed 1 --threads 1 --op-expert-share 0 --op-pace 1 --out "$f" > /dev/null ;;
  esac
}
train() {  # name
  local d="$out/gcbc_$1"
  if [ ! -f "$d/done" ]; then
    data "$1"
    rm -rf "$d"
    $B/pg-train --method gcbc --data "$out/$1.h5" --steps 10000 --seed 1 --threads 1 --checkpoint-every 0 \
        --val-data "$run/expert.h5" --val-every 2500 --val-per-task 5 --out "$d" > "$out/gcbc_$1.log" 2>&1
    touch "$d/done"
  fi
}
( train expert25; train pace16; train operator ) &
a=$!
( train chained; train play ) &
b=$!
wait $a $b
for n in expert25 chained play pace16 operator; do
  printf '%-9s val success at 2.5k/5k/7.5k/10k: %s\n' "$n" \
      "$(awk -F, 'NR > 1 && $8 != "" {printf "%.1f ", 100 * $8}' "$out/gcbc_$n/metrics.csv")"
done
