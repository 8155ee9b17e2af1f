#!/usr/bin/env bash
# Submits a sweep to Slurm as an array of N shards and a merge job that runs after every shard
# (docs/sweeps.md, "A cluster"):
#
#   scripts/slurm/submit.sh SPEC.yaml DIR N [sbatch options...]
#
# Prints the two job ids ("array JOB" and "merge JOB"). The options go to both sbatch calls
# (--partition, --time, --account, ...). OSCLAB names the program; default: osclab on PATH, else
# this checkout's build/apps/osclab. Exit 2: bad arguments; 1: sbatch refused.
set -euo pipefail

here=$(cd -- "$(dirname -- "$0")" && pwd)
usage="usage: $0 SPEC.yaml DIR N [sbatch options...]"
if [[ $# -lt 3 ]]; then
    echo "$usage" >&2
    exit 2
fi
spec=$1 dir=$2 shards=$3
shift 3
for a in "$spec" "$dir"; do
    # An option where a file belongs; a file whose name starts with - is given as ./-NAME.
    [[ $a != -* ]] || { echo "$0: '$a' is not a file name (a name starting with - is ./$a); $usage" >&2; exit 2; }
done
# Slurm expands % patterns (%j, %x, %A ...) in the job's paths: a folder with % in its name
# would be another folder to the job (and its launch fails). Refused rather than escaped, since
# Slurm's escaping of % differs between its versions.
for a in "$spec" "$dir"; do
    [[ $a != *%* ]] || { echo "$0: '$a': a path with % cannot go to Slurm (it expands % patterns such as %j); choose a name without %" >&2; exit 2; }
done
[[ -f $spec ]] || { echo "$0: $spec: no such spec" >&2; exit 2; }
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "$0: N: '$shards' is not a whole number >= 1" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "$0: sbatch is not installed (Debian slurm-client)" >&2; exit 2; }
if [[ -z ${OSCLAB:-} ]]; then
    OSCLAB=$(command -v osclab || echo "$here/../../build/apps/osclab")
fi
[[ -x $OSCLAB ]] || { echo "$0: $OSCLAB is not a program (build first, or set OSCLAB)" >&2; exit 2; }
OSCLAB=$(cd -- "$(dirname -- "$OSCLAB")" && pwd)/$(basename -- "$OSCLAB")
export OSCLAB
spec=$(cd -- "$(dirname -- "$spec")" && pwd)/$(basename -- "$spec")
mkdir -p -- "$dir"
dir=$(cd -- "$dir" && pwd)
[[ $dir != *%* && $spec != *%* ]] || { echo "$0: $dir: a path with % cannot go to Slurm; choose a name without %" >&2; exit 2; }

array=$(sbatch --parsable --chdir="$dir" --array=0-$((shards - 1)) "$@" \
    "$here/sweep.sbatch" "$spec" "$dir") || exit 1
array=${array%%;*}
merge=$(sbatch --parsable --chdir="$dir" --dependency=afterany:"$array" --kill-on-invalid-dep=yes \
    "$@" "$here/merge.sbatch" "$dir") || exit 1
echo "array ${array}"
echo "merge ${merge%%;*}"
