#!/usr/bin/env bash
# A wirewave study as a Slurm array job: each array task runs one deterministic share of the
# cases (wirewave reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT when
# --shard is absent) into OUT/shard_<task id>. Merge afterwards:
#   wirewave sweep-merge OUT/shard_* -o OUT/merged
# Submit (here 8 shares, 2 cores each):
#   STUDY=scenes/studies/paper_pantograph.study.toml OUT=runs/pantograph sbatch --array=1-8 scripts/slurm/sweep.sbatch
#SBATCH --job-name=wirewave-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=wirewave-sweep-%A_%a.log
set -euo pipefail
: "${STUDY:?set STUDY to the study file}"
: "${OUT:?set OUT to the output folder}"
WIREWAVE="${WIREWAVE:-wirewave}"
mkdir -p "$OUT"
"$WIREWAVE" sweep "$STUDY" --jobs "${SLURM_CPUS_PER_TASK:-2}" --no-case-reports --quiet \
  -o "$OUT/shard_${SLURM_ARRAY_TASK_ID:?run this as an array job (sbatch --array=1-N)}"
