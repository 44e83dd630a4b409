#!/usr/bin/env bash
# Seeds a --full run directory with the models already trained by exactly the commands
# main_job.sh --full would run (same data content, method, steps, seed, thread count, config,
# binaries of 728d4aa), so that main_job.sh --full trains only what is missing.
# Usage: seed_full.sh MAINRUN SEEDRUN OUT   (here: runs/mj17 runs/mj17seeds runs/full18)
set -euo pipefail
src=$1; seeds=$2; out=$3
settings="full=1 play_minutes=360 demos=100/10/10 steps=22500/22500/2500/5000 seeds=1 2 3 levels=0 0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4 ablation=30 60 90 180 360 val_every=5000/500/2000"
mkdir -p "$out/.stages" "$out/models"
printf '%s\n' "$settings" > "$out/.stages/settings"
mk() { printf '%s\n' "$settings" > "$out/.stages/$1.done"; }
# The main job's two files: pg-collect play --minutes 360 --seed 1 and pg-collect expert --demos 100
# --val 10 --test 10 --seed 1, the commands --full runs.
cp -a "$src/play.h5" "$src/expert.h5" "$out/"; mk collect_play; mk collect_expert
seedm() { # src dst
  cp -a "$1" "$2"; if [ -f "$1.log" ]; then cp -a "$1.log" "$2.log"; fi; touch "$2/done"; echo "seeded $2 <- $1"; }
for m in gcbc_s1 lmp_s1 bc_s1 mtbc_s1; do seedm "$src/models/$m" "$out/models/$m"; done
for s in 2 3; do seedm "$seeds/lmp_s$s" "$out/models/lmp_s$s"; done
