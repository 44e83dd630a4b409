#!/usr/bin/env bash
# Seeds a --full run directory with models already trained by exactly the commands the script
# would run (same data content, method, steps, seed, thread count, config), so that
# main_job.sh --full trains only what is missing. Usage: seed_full.sh MAINRUN OUT
set -euo pipefail
src=$1; out=$2
M=/work/main/runs
settings="full=1 play_minutes=360 demos=100/10/10 steps=22500/22500/2500/5000 seeds=1 2 3 levels=0 0.05 0.1 0.15 0.2 0.25 0.3 0.35 0.4 ablation=30 60 90 180 360 val_every=5000/500/2000"
mkdir -p "$out/.stages" "$out/models" "$out/ablation"
printf '%s\n' "$settings" > "$out/.stages/settings"
mk() { printf '%s\n' "$settings" > "$out/.stages/$1.done"; }
cp -a $src/play.h5 $src/expert.h5 "$out/"; mk collect_play; mk collect_expert
seedm() { # src dst
  cp -a "$1" "$2"; [ -f "$1.log" ] && cp -a "$1.log" "$2.log"; touch "$2/done"; echo "seeded $2 <- $1"; }
for m in gcbc_s1 lmp_s1 bc_s1 mtbc_s1; do seedm $src/models/$m "$out/models/$m"; done
for s in 2 3; do
  seedm /work/exp14/gcbc_p360_22k_s$s "$out/models/gcbc_s$s"
  seedm $M/full13/models/mtbc_s$s "$out/models/mtbc_s$s"
done
seedm /work/exp15/lmp_p360_s2 "$out/models/lmp_s2"
for m in 30 60 90; do seedm $M/full13/ablation/lmp_$m "$out/ablation/lmp_$m"; done
seedm $M/full13/models/lmp_s1 "$out/ablation/lmp_180"
for m in 30 60 90; do cp -a $M/full13/ablation/play_$m.h5 "$out/ablation/"; mk ablation_play_$m; done
cp -a $M/mj12/play.h5 "$out/ablation/play_180.h5"; mk ablation_play_180
seedm /work/exp14/gcbc22k_s1 "$out/ablation/gcbc_180"
