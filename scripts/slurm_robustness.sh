#!/usr/bin/env bash
# A robustness sweep spread over a Slurm job array: each array task runs one shard, a last job
# merges the parts into exactly the result of one run (pg-robustness --merge).
#
#   sbatch --array=0-15 scripts/slurm_robustness.sh OUT EXPERT.h5 MODEL_DIR...
#   # when all array tasks are done (or chain with --dependency=afterok:<jobid>):
#   build/pg-robustness --merge OUT/part_* --out OUT/merged
#
# Every shard is deterministic and independent: a failed array task can simply be re-run.
#SBATCH --job-name=pg-robustness
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
out="$1"; tasks="$2"; shift 2
k=${SLURM_ARRAY_TASK_ID:?run under sbatch --array}
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}
cd "${SLURM_SUBMIT_DIR:-.}"
build/pg-robustness --models "$@" --tasks "$tasks" --split test --max-perturb 0.4 \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --shard "$k/$n" --out "$out/part_$k"
