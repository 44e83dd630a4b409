#!/usr/bin/env bash
# Copies the small, human-readable results of a main-job run directory into docs/ (no datasets,
# no weights): the job's resolved settings and log, every model's resolved config and training
# curve, the evaluation tables, per-rollout records and contact sheets, the robustness tables and
# plots, the ablation tables and plot, and the latent plot if present.
#
#   scripts/publish_results.sh RUN_DIR DOCS_DIR      e.g. runs/full docs/results/full
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: scripts/publish_results.sh RUN_DIR DOCS_DIR" >&2; exit 2; }
run=$1; dst=$2
[ -f "$run/main_job.json" ] || { echo "publish_results.sh: error: $run/main_job.json: not a main-job run directory" >&2; exit 2; }
mkdir -p "$dst/curves"
cp "$run/main_job.json" "$dst/"
[ -f "$run/stage_times.md" ] && cp "$run/stage_times.md" "$dst/"
[ -f "$run/main_job.log" ] && tr '\r' '\n' < "$run/main_job.log" | grep -a -v -E '^ *\[ *[0-9]+s\] |rollouts \(|demos \(|steps \(|frames \(' > "$dst/main_job.log" || true
for d in "$run"/models/* "$run"/ablation/lmp_* "$run"/ablation/gcbc_*; do
  [ -d "$d" ] || continue
  name=$(basename "$d")
  cp "$d/config.json" "$dst/curves/${name}_config.json"
  if [ -f "$d/curve.png" ]; then
    cp "$d/curve.png" "$dst/curves/$name.png"
    cp "$d/metrics.csv" "$dst/curves/${name}_metrics.csv"
    [ -f "$d/best/score.json" ] && cp "$d/best/score.json" "$dst/curves/${name}_best.json"
  else  # bc: one curve per task; keep one as an example, and every task's best validation
    for t in push_red; do [ -f "$d/$t/curve.png" ] && cp "$d/$t/curve.png" "$dst/curves/${name}_$t.png"; done
    for t in "$d"/*/; do
      [ -f "$t/best/score.json" ] && printf '%s %s\n' "$(basename "$t")" "$(tr -d ' \n' < "$t/best/score.json")"
    done > "$dst/curves/${name}_best.txt"
  fi
done
copy_eval() {  # src dst
  [ -d "$1" ] || return 0
  mkdir -p "$2"
  for f in config.json models.json records.csv results.md summary.csv robustness.png robustness_per_task.png; do
    [ -f "$1/$f" ] && cp "$1/$f" "$2/"
  done
  [ -d "$1/videos" ] && cp "$1"/videos/sheet_*.png "$2/" 2>/dev/null || true
}
copy_eval "$run/eval" "$dst/eval"
copy_eval "$run/robustness" "$dst/robustness"
if [ -d "$run/ablation" ]; then
  mkdir -p "$dst/ablation"
  [ -f "$run/ablation/ablation.png" ] && cp "$run/ablation/ablation.png" "$dst/ablation/"
  for e in "$run"/ablation/eval_*; do copy_eval "$e" "$dst/ablation/$(basename "$e")"; done
fi
for f in latent.png latent.csv latent_config.json; do [ -f "$run/latent/$f" ] && cp "$run/latent/$f" "$dst/"; done
echo "published $run -> $dst ($(du -sh "$dst" | cut -f1))"
