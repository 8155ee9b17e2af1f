#!/usr/bin/env bash
# The merge job after a sweep's job array (docs/sweeps.md, "A cluster"):
#
#   sbatch --dependency=afterany:ARRAY_JOB_ID scripts/slurm/merge.sbatch DIR [TABLE]
#
# Writes TABLE (default DIR/table.csv) from every row in DIR. afterany, not afterok: a task whose
# cases failed exits 1 but its rows (with their errors) are in DIR; merge itself fails, naming
# the cases, if rows are missing. OSCLAB names the program (default: osclab on PATH).
#SBATCH --job-name=osclab-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail

if [[ $# -lt 1 || $# -gt 2 ]]; then
    echo "usage: sbatch --dependency=afterany:JOB merge.sbatch DIR [TABLE]" >&2
    exit 2
fi
osclab=${OSCLAB:-osclab}
exec "$osclab" sweep merge "$1" --out "${2:-$1/table.csv}"
