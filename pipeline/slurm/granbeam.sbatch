#!/usr/bin/env bash
# The whole DAG of one profile inside one SLURM allocation (docs/pipeline.md):
#   sbatch -n 32 --time=24:00:00 pipeline/slurm/granbeam.sbatch            # PROFILE=quick
#   sbatch -n 128 --time=48:00:00 --export=ALL,PROFILE=paper pipeline/slurm/granbeam.sbatch
# make runs SLURM_NTASKS recipes side by side, each as its own job step on one core
# (--exclusive: steps do not share cores; without it every step claims the whole allocation and
# they run one after another). Simulations get SIGUSR1 120 s before the time limit (--signal on
# the step: B:USR1 would signal this batch script instead), write <output>.interrupted.h5 and exit
# 3; resubmitting this script resumes every interrupted stage from its checkpoint and reruns
# nothing that finished.
#SBATCH --job-name=granbeam
#SBATCH --cpus-per-task=1
#SBATCH --output=logs/slurm-%j.out
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
PROFILE=${PROFILE:-quick}
# Build once on the allocation's first node (not as a step: compilation uses make's own -j).
make build JOBS="${SLURM_CPUS_ON_NODE:-2}"
exec make -k -j "${SLURM_NTASKS:-1}" PROFILE="$PROFILE" \
  LAUNCH="srun --exclusive -n1 -c1 --signal=USR1@120"
