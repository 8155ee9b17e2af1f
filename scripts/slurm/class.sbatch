#!/usr/bin/env bash
# Grading a class on Slurm (docs/teaching.md, "A class"): one shard of the submissions per task of
# a job array, then the merge job that writes OUT/class.csv from every shard's grades:
#
#   sbatch --array=0-(N-1) scripts/slurm/class.sbatch shard SUBMISSIONS OUT [check options...]
#   sbatch --dependency=afterany:ARRAY scripts/slurm/class.sbatch merge SUBMISSIONS OUT
#
# Task I runs `osclab check lab4 --class SUBMISSIONS --out OUT --shard I/N` with
# N = SLURM_ARRAY_TASK_COUNT; the check options (--pairs, --seed, --hidden, --items,
# --no-experiments, --cpu, --memory) go to every check. OUT must be on a file system every node
# sees. OSCLAB names the program (default: osclab on PATH). scripts/slurm/check-class.sh submits
# both.
#SBATCH --job-name=osclab-class
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

usage="usage: sbatch --array=0-(N-1) class.sbatch shard SUBMISSIONS OUT [check options...]; sbatch class.sbatch merge SUBMISSIONS OUT"
if [[ $# -lt 3 || ( $1 != shard && $1 != merge ) ]]; then
    echo "$usage" >&2
    exit 2
fi
mode=$1 submissions=$2 out=$3
shift 3
osclab=${OSCLAB:-osclab}
if [[ $mode == merge ]]; then
    exec "$osclab" check lab4 --class "$submissions" --out "$out" --merge
fi
if [[ -z ${SLURM_ARRAY_TASK_ID:-} || -z ${SLURM_ARRAY_TASK_COUNT:-} ]]; then
    echo "class.sbatch: a shard is a task of a job array (submit it with sbatch --array=0-(N-1))" >&2
    exit 2
fi
exec "$osclab" check lab4 --class "$submissions" --out "$out" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" "$@"
