#!/usr/bin/env bash
# One shard of an osclab sweep per task of a Slurm job array (docs/sweeps.md, "A cluster"):
#
#   sbatch --array=0-(N-1) scripts/slurm/sweep.sbatch SPEC.yaml DIR
#
# Task I runs `osclab sweep SPEC --out DIR --shard I/N --resume` with N = SLURM_ARRAY_TASK_COUNT,
# so a requeued task skips the cases it has done. DIR must be on a file system every node sees;
# the shards share it (each row is written whole under a process-unique name, then renamed).
# OSCLAB names the program (default: osclab on PATH); sbatch exports the submitting shell's
# environment. scripts/slurm/submit.sh submits this array and the merge job after it.
#SBATCH --job-name=osclab-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [[ $# -ne 2 ]]; then
    echo "usage: sbatch --array=0-(N-1) sweep.sbatch SPEC.yaml DIR" >&2
    exit 2
fi
if [[ -z ${SLURM_ARRAY_TASK_ID:-} || -z ${SLURM_ARRAY_TASK_COUNT:-} ]]; then
    echo "sweep.sbatch: not a task of a job array (submit it with sbatch --array=0-(N-1))" >&2
    exit 2
fi
osclab=${OSCLAB:-osclab}
exec "$osclab" sweep "$1" --out "$2" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" --resume
