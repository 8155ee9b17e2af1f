#!/usr/bin/env bash
# Grades a class on Slurm (docs/teaching.md, "A class"): the submissions in N shards as a job
# array, and the merge job that writes OUT/class.csv after every shard:
#
#   scripts/slurm/check-class.sh SUBMISSIONS OUT N [check options...]
#
# The check options (--pairs, --seed, --hidden FILE, --items, --no-experiments, --cpu, --memory)
# go to every submission's check. Slurm's own options come from its environment (SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...). Prints the two job ids ("array JOB" and "merge JOB").
# OSCLAB names the program; default: osclab on PATH, else this checkout's build/apps/osclab.
# Exit 2: bad arguments; 1: sbatch refused.
set -euo pipefail

here=$(cd -- "$(dirname -- "$0")" && pwd)
usage="usage: $0 SUBMISSIONS OUT N [check options...]"
if [[ $# -lt 3 ]]; then
    echo "$usage" >&2
    exit 2
fi
submissions=$1 out=$2 shards=$3
shift 3
for a in "$submissions" "$out"; do
    [[ $a != -* ]] || { echo "$0: '$a' is not a folder name (a name starting with - is ./$a); $usage" >&2; exit 2; }
    # Slurm expands % patterns (%j, %x, %A ...) in a job's paths
    [[ $a != *%* ]] || { echo "$0: '$a': a path with % cannot go to Slurm (it expands % patterns such as %j); choose a name without %" >&2; exit 2; }
done
[[ -d $submissions ]] || { echo "$0: $submissions: no such folder of submissions" >&2; exit 2; }
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "$0: N: '$shards' is not a whole number >= 1" >&2; exit 2; }
args=("$@")
for ((k = 0; k < ${#args[@]}; ++k)); do
    case ${args[k]} in
        --hidden) # every task reads it: an absolute path
            [[ $((k + 1)) -lt ${#args[@]} && -f ${args[k + 1]} ]] || { echo "$0: --hidden: no such file '${args[k + 1]:-}'" >&2; exit 2; }
            args[k + 1]=$(cd -- "$(dirname -- "${args[k + 1]}")" && pwd)/$(basename -- "${args[k + 1]}") ;;
        --class | --out | --shard | --merge | --jobs)
            echo "$0: ${args[k]} is this script's to set; $usage" >&2; exit 2 ;;
    esac
done
command -v sbatch > /dev/null || { echo "$0: sbatch is not installed (Debian slurm-client)" >&2; exit 2; }
if [[ -z ${OSCLAB:-} ]]; then
    OSCLAB=$(command -v osclab || echo "$here/../../build/apps/osclab")
fi
[[ -x $OSCLAB ]] || { echo "$0: $OSCLAB is not a program (build first, or set OSCLAB)" >&2; exit 2; }
OSCLAB=$(cd -- "$(dirname -- "$OSCLAB")" && pwd)/$(basename -- "$OSCLAB")
export OSCLAB
submissions=$(cd -- "$submissions" && pwd)
mkdir -p -- "$out"
out=$(cd -- "$out" && pwd)
[[ $out != *%* && $submissions != *%* ]] || { echo "$0: $out: a path with % cannot go to Slurm; choose a name without %" >&2; exit 2; }

array=$(sbatch --parsable --chdir="$out" --array=0-$((shards - 1)) \
    "$here/class.sbatch" shard "$submissions" "$out" ${args[@]+"${args[@]}"}) || exit 1
array=${array%%;*}
merge=$(sbatch --parsable --chdir="$out" --dependency=afterany:"$array" --kill-on-invalid-dep=yes \
    --output=slurm-merge-%j.out "$here/class.sbatch" merge "$submissions" "$out") || exit 1
echo "array ${array}"
echo "merge ${merge%%;*}"
