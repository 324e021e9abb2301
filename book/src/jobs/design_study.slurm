#!/bin/bash
# A design study as a Slurm job array: one shard per array task, each an independent process.
# Submit from the repository root (the log folder must exist first):
#   mkdir -p results/power_study
#   jobs=$(sbatch --parsable book/src/jobs/design_study.slurm)
#   sbatch --dependency=afterok:$jobs --wrap "hexopt study merge results/power_study"
#SBATCH --job-name=hexopt-power-study
#SBATCH --array=1-4
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=results/power_study/slurm-%a.log

hexopt study design scenarios/loading_set1.toml \
  --param machine.actuator.power.engine_power --values 60e3,90e3,125e3,160e3 \
  --out results/power_study \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"
