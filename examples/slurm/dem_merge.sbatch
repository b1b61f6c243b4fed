#!/bin/bash
# Merges the part files of examples/slurm/dem_campaign.sbatch into one dem.h5 with the
# critical-stress fits and the figures (paper Figs. 7-9).
#SBATCH --job-name=dispmix-dem-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=00:30:00
set -euo pipefail

out=${DISPMIX_OUT:-dem-parts}
dispmix dem merge "$out"/part-*.h5 --out dem.h5
