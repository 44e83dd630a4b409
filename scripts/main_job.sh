#!/usr/bin/env bash
# The main job: the paper's experiment end to end on the built-in default — collect play and
# expert data, train Play-LMP, Play-GCBC, BC (18 policies) and Multitask BC, evaluate them on the
# 18 tasks (held-out test demos), run the robustness sweep to 0.4 m, print the paper-style table
# and write the plots. Every stage writes into OUT and is skipped when its marker says it was
# completed (OUT/.stages/STAGE.done, written after all its outputs; a trained model: DIR/done), so a
# killed run continues where it stopped (training resumes from its checkpoint). The settings are
# recorded in OUT/.stages/settings: a rerun with other settings is refused (use another --out or
# remove OUT), as is an OUT with outputs but no markers. SIGTERM/SIGINT stop every job it started.
#
#   scripts/main_job.sh [--full] [--out DIR] [--threads N]
#
# default  22-28 minutes on 2 cores (1305 s at 728d4aa on a faster machine; 1647 s at 74ed49c; 1653 s at df50419 with 180 min of play and 15k GCBC
#          updates; 1904 s at 4b05114 with GCBC's products in float32): 360 min of play, 100/10/10
#          expert demos per task, 22.5k updates for LMP and GCBC, 5k for Multitask BC, up to 2.5k per
#          BC task (a task stops once all 10 of its validation instances succeed), each model kept at
#          its best closed-loop validation success (val split; every 5k updates for LMP and GCBC),
#          robustness at 0, 0.1, ..., 0.4 m.
# --full   the paper-scale experiment: 360 min of play, 100/10/10 demos per task, 3 seeds of every
#          method, robustness at 0, 0.05, ..., 0.4 m (4 methods: seed 1), and the data ablation
#          (30/60/90/180/360 min).
set -euo pipefail
cd "$(dirname "$0")/.."
# A signal stops every job this script started: the training lanes (each forwards TERM to its
# pg-train) and the stage command running (started in the background and waited for, so the trap
# runs at once). Not `kill 0`: that would also hit a caller sharing our process group.
stop_jobs() {
  trap - TERM INT
  echo "main_job.sh: stopped by a signal: stopping its jobs" >&2
  local p
  for p in $(jobs -p); do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  exit "$1"
}
trap 'stop_jobs 143' TERM
trap 'stop_jobs 130' INT
run() { "$@" & wait $!; }  # a stage command, interruptible by the trap
full=0
out=""
threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    --out) out="$2"; shift ;;
    --threads) threads="$2"; shift ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "main_job.sh: error: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
B=build
# The data and schedules are the same for both; --full adds seeds, robustness levels and the ablation.
play_min=${PG_PLAY_MINUTES:-360}; demos=${PG_DEMOS:-100}; val=10; test=10
steps_lmp=${PG_STEPS_LMP:-22500}; steps_gcbc=${PG_STEPS_GCBC:-22500}; steps_bc=${PG_STEPS_BC:-2500}; steps_mtbc=${PG_STEPS_MTBC:-5000}
if [ $full -eq 1 ]; then
  out=${out:-runs/full}
  seeds="1 2 3"; levels="0 0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4"; ablation="30 60 90 180 360"
else
  out=${out:-runs/main}
  seeds="1"; levels="0 0.1 0.2 0.3 0.4"; ablation=""
fi
# Closed-loop validation during training (pg-train --val-data: the expert set's val split, the
# protocol of pg-eval): the weights with the best validation success are the model.
val_every_play=${PG_VAL_EVERY_PLAY:-5000}; val_every_bc=${PG_VAL_EVERY_BC:-500}; val_every_mtbc=${PG_VAL_EVERY_MTBC:-2000}
mkdir -p "$out"
# What the results depend on (not --threads: datasets, models and evaluations are the same for
# every thread count). A stage is done only through its marker; other settings are refused.
marks=$out/.stages
settings="full=$full play_minutes=$play_min demos=$demos/$val/$test steps=$steps_lmp/$steps_gcbc/$steps_bc/$steps_mtbc seeds=$seeds levels=$levels ablation=$ablation val_every=$val_every_play/$val_every_bc/$val_every_mtbc"
if [ -f "$marks/settings" ]; then
  if [ "$(cat "$marks/settings")" != "$settings" ]; then
    echo "main_job.sh: error: $out was made with other settings ($(cat "$marks/settings")), not ($settings): use another --out or remove $out" >&2
    exit 2
  fi
else
  for f in play.h5 expert.h5 models eval latent robustness ablation; do
    if [ -e "$out/$f" ]; then
      echo "main_job.sh: error: $out/$f exists but $out has no stage markers ($marks/settings): made by an older main_job.sh or by hand; use another --out or remove $out" >&2
      exit 2
    fi
  done
  mkdir -p "$marks"
  printf '%s\n' "$settings" > "$marks/settings.tmp.$$" && mv -f "$marks/settings.tmp.$$" "$marks/settings"
fi
done_mark() { [ -f "$marks/$1.done" ]; }  # whether stage $1 completed (all its outputs written)
mark_done() { printf '%s\n' "$settings" > "$marks/$1.done.tmp.$$" && mv -f "$marks/$1.done.tmp.$$" "$marks/$1.done"; }
t0=$(date +%s)
stage_names=(); stage_starts=()
stage() {
  printf '\n== [%4ds] %s\n' $(( $(date +%s) - t0 )) "$*" >&2
  stage_names+=("${1%%:*}"); stage_starts+=("$(date +%s)")
}
git_hash=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
cat > "$out/main_job.json" <<JSON
{"command": "scripts/main_job.sh$([ $full -eq 1 ] && echo ' --full')", "git": "$git_hash", "play_minutes": $play_min,
 "demos": $demos, "val": $val, "test": $test, "steps": {"lmp": $steps_lmp, "gcbc": $steps_gcbc, "bc": $steps_bc, "mtbc": $steps_mtbc},
 "seeds": "$seeds", "levels": "$levels", "threads": $threads,
 "validation": {"every": {"play": $val_every_play, "bc": $val_every_bc, "mtbc": $val_every_mtbc}, "per_task": {"play": 5, "bc": $val, "mtbc": 5}}}
JSON

stage "collect: $play_min minutes of play"
done_mark collect_play || { run $B/pg-collect play --minutes "$play_min" --seed 1 --threads "$threads" --out "$out/play.h5"; mark_done collect_play; }
stage "collect: expert demos ($demos train / $val val / $test test per task)"
done_mark collect_expert || { run $B/pg-collect expert --demos "$demos" --val "$val" --test "$test" --seed 1 --threads "$threads" --out "$out/expert.h5"; mark_done collect_expert; }

# Training runs in $threads parallel lanes of one torch thread each: at these model sizes two
# one-thread trainings do ~1.8x the work of one two-thread training (build/benchmarks/learning_bench:
# an LMP step took 123 ms on 1 thread, 112 ms on 2). A model is
# reproducible from its seed and thread count, so the lane layout never changes a result.
train_cmd() {  # method data steps seed dir: the command that trains (or resumes) one model
  local dir="$5" every per stop=""
  case "$1" in
    lmp|gcbc) every=$val_every_play; per=5 ;;
    # A BC task stops once all its validation instances succeed: its best weights cannot improve
    # (the earliest of equal scores is kept), so its model is the full schedule's.
    bc) every=$val_every_bc; per=$val; stop=" --val-stop 1" ;;
    *) every=$val_every_mtbc; per=5 ;;
  esac
  if [ -f "$dir/config.json" ]; then
    echo "$B/pg-train --resume $dir"
  else
    echo "$B/pg-train --method $1 --data $2 --steps $3 --seed $4 --threads 1 --checkpoint-every 500 --out $dir --val-data $out/expert.h5 --val-every $every --val-per-task $per$stop"
  fi
}
queue=()
enqueue() {  # method data steps seed dir
  [ -f "$5/done" ] || queue+=("$5|$(train_cmd "$@")")
}
run_queue() {  # runs the queued trainings, $threads at a time, with a progress line every 10 s
  local running=() item dir cmd i line
  while [ ${#queue[@]} -gt 0 ] || [ ${#running[@]} -gt 0 ]; do
    while [ ${#running[@]} -lt "$threads" ] && [ ${#queue[@]} -gt 0 ]; do
      item=${queue[0]}; queue=("${queue[@]:1}")
      dir=${item%%|*}; cmd=${item#*|}
      mkdir -p "$(dirname "$dir")"
      echo "   start $(basename "$dir"): $cmd" >&2
      # The lane forwards a TERM to its training, so stopping a lane never leaves pg-train running.
      ( $cmd > "$dir.log" 2>&1 & c=$!; trap 'kill $c 2>/dev/null' TERM; wait $c && touch "$dir/done" ) &
      running+=("$!|$dir")
    done
    run sleep 10  # (interruptible: a signal is handled at once)
    local still=()
    for i in "${running[@]}"; do
      dir=${i#*|}
      if kill -0 "${i%%|*}" 2>/dev/null; then
        still+=("$i")
        line=$(tr '\r' '\n' < "$dir.log" | { grep -aE 'step | steps \(' || true; } | tail -n 1 | sed 's/^pg-train //')
        printf '   [%4ds] %-12s %s\n' $(( $(date +%s) - t0 )) "$(basename "$dir")" "$line" >&2
      else
        if ! wait "${i%%|*}"; then
          echo "main_job.sh: error: training $dir failed (see $dir.log):" >&2; tail -n 3 "$dir.log" >&2
          for j in "${running[@]}"; do kill "${j%%|*}" 2>/dev/null || true; done  # no orphans
          exit 1
        fi
        echo "   done  $(basename "$dir")" >&2
      fi
    done
    running=("${still[@]+"${still[@]}"}")
  done
}
models=()
# The longest trainings first, so that the lanes finish together: with two lanes GCBC (3 x 1024 in
# bfloat16, 22.5k updates, about 1000 s) and LMP (about 1150 s) start together, BC (bfloat16, about
# 300 s) follows GCBC in its lane, and Multitask BC (about 120 s) the first lane to free. The
# evaluation lists the models as before.
for s in $seeds; do
  enqueue gcbc "$out/play.h5" "$steps_gcbc" "$s" "$out/models/gcbc_s$s"
  enqueue lmp "$out/play.h5" "$steps_lmp" "$s" "$out/models/lmp_s$s"
  enqueue bc "$out/expert.h5" "$steps_bc" "$s" "$out/models/bc_s$s"
  enqueue mtbc "$out/expert.h5" "$steps_mtbc" "$s" "$out/models/mtbc_s$s"
  models+=("$out/models/bc_s$s" "$out/models/lmp_s$s" "$out/models/gcbc_s$s" "$out/models/mtbc_s$s")
done
stage "train: Play-LMP ($steps_lmp updates), Play-GCBC ($steps_gcbc), Multitask BC ($steps_mtbc), BC (18 x $steps_bc); seeds $seeds; $threads at a time"
run_queue

stage "evaluate: 18 tasks, test split"
done_mark eval || { run $B/pg-eval --models "${models[@]}" --tasks "$out/expert.h5" --split test \
    --threads "$threads" --video 1 --out "$out/eval" > /dev/null; mark_done eval; }
stage "latent plans: t-SNE of 512 play windows and the validation demos (Play-LMP seed 1)"
done_mark latent || { run $B/pg-plot latent --model "$out/models/lmp_s1" --play "$out/play.h5" --tasks "$out/expert.h5" \
    --out "$out/latent" > /dev/null; mark_done latent; }
stage "robustness: levels $levels m"
rmodels=("$out/models/lmp_s1" "$out/models/gcbc_s1" "$out/models/bc_s1" "$out/models/mtbc_s1")
done_mark robustness || { run $B/pg-robustness --models "${rmodels[@]}" --tasks "$out/expert.h5" --split test \
    --levels $levels --threads "$threads" --stop-on-success --out "$out/robustness" > /dev/null; mark_done robustness; }

if [ -n "$ablation" ]; then
  stage "ablation: LMP and GCBC on the first $ablation minutes of play"
  mkdir -p "$out/ablation"
  for m in $ablation; do
    [ "$m" = "$play_min" ] && continue  # the main models are the full-play point
    # Play is collected in independently seeded 10-minute slots: the first M minutes of the
    # full set are exactly what --minutes M with the same seed collects.
    done_mark "ablation_play_$m" || { run $B/pg-collect play --minutes "$m" --seed 1 --threads "$threads" --out "$out/ablation/play_$m.h5"; mark_done "ablation_play_$m"; }
    enqueue lmp "$out/ablation/play_$m.h5" "$steps_lmp" 1 "$out/ablation/lmp_$m"
    enqueue gcbc "$out/ablation/play_$m.h5" "$steps_gcbc" 1 "$out/ablation/gcbc_$m"
  done
  run_queue
  abl=()
  for m in $ablation; do
    if [ "$m" = "$play_min" ]; then  # seed 1 of the main models, as at the other points
      l=$out/models/lmp_s1; g=$out/models/gcbc_s1
    else
      l=$out/ablation/lmp_$m; g=$out/ablation/gcbc_$m
    fi
    done_mark "ablation_eval_$m" || { run $B/pg-eval --models "$l" "$g" \
        --tasks "$out/expert.h5" --threads "$threads" --out "$out/ablation/eval_$m" > /dev/null; mark_done "ablation_eval_$m"; }
    abl+=("$m=$out/ablation/eval_$m")
  done
  done_mark ablation_plot || { run $B/pg-plot ablation --eval "${abl[@]}" --expert "$out/eval" --out "$out/ablation/ablation.png"; mark_done ablation_plot; }
fi

stage "done in $(( $(date +%s) - t0 )) s: $out/eval/results.md, $out/robustness/robustness.png"
{
  echo "| stage | wall time (s) |"; echo "|---|---|"
  for i in $(seq 0 $(( ${#stage_names[@]} - 2 ))); do
    echo "| ${stage_names[$i]} | $(( ${stage_starts[$((i + 1))]} - ${stage_starts[$i]} )) |"
  done
  echo "| total | $(( $(date +%s) - t0 )) |"
} | tee "$out/stage_times.md" >&2
sed -n '/## 18-task success/,/## Per task/p' "$out/eval/results.md" | sed '$d'
sed -n '/## Success % against/,$p' "$out/robustness/results.md"
