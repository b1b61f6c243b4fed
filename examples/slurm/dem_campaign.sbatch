#!/bin/bash
# The DEM campaign of a dispmix case as a Slurm job array: task K of N runs every N-th DEM run
# (`dispmix dem campaign --shard K/N`), each writing its own part file; a dependent job merges
# the parts and fits the critical-stress law.
#
#   sbatch --array=0-15 examples/slurm/dem_campaign.sbatch my_case.toml
#   sbatch --dependency=afterok:<jobid> examples/slurm/dem_merge.sbatch my_case.toml
#
# A killed or preempted task resubmitted with the same array index resumes: the runs it finished
# are kept in its runs directory and skipped.
#SBATCH --job-name=dispmix-dem
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=12:00:00
#SBATCH --output=dem-%A_%a.out
set -euo pipefail

case_file=${1:?usage: sbatch --array=0-N examples/slurm/dem_campaign.sbatch CASE.toml}
out=${DISPMIX_OUT:-dem-parts}
mkdir -p "$out"
shards=$((SLURM_ARRAY_TASK_MAX + 1))
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}

dispmix dem campaign "$case_file" \
    --shard "${SLURM_ARRAY_TASK_ID}/${shards}" \
    --runs-dir "$out/runs-${SLURM_ARRAY_TASK_ID}" \
    --out "$out/part-${SLURM_ARRAY_TASK_ID}.h5"
