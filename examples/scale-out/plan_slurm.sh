#!/usr/bin/env bash
# Submits a `tipforge plan` batch to Slurm as a job array of N shards (plan_slurm.sbatch) and a
# merge job that runs when every shard succeeded (docs/scale-out.md). Prints the two job ids.
#
#   plan_slurm.sh N OUT DESIGN OBJECTS_LIST [tipforge plan flags...]
#
# OUT must be on a file system every node sees. Environment: TIPFORGE (default tipforge), SBATCH
# (default sbatch), SBATCH_FLAGS (extra sbatch flags, e.g. "--partition=short").
set -euo pipefail
if (($# < 4)); then
  echo "usage: $0 N OUT DESIGN OBJECTS_LIST [tipforge plan flags...]" >&2
  exit 1
fi
here=$(cd "$(dirname "$0")" && pwd)
n=$1 out=$2 design=$3 list=$4
shift 4
sbatch=${SBATCH:-sbatch}
tipforge=${TIPFORGE:-tipforge}
mkdir -p "$out"
shards=()
for ((i = 0; i < n; i++)); do shards+=("$out/shard-$i"); done
# shellcheck disable=SC2086
array=$($sbatch --parsable ${SBATCH_FLAGS:-} --chdir="$PWD" --array=0-$((n - 1)) \
  --export=ALL,TIPFORGE="$tipforge" "$here/plan_slurm.sbatch" "$out" "$design" "$list" "$@")
array=${array%%;*}
# The merge's exit 4 (a pair without a grasp) is a result too.
merge_command=$(printf '%q ' "$tipforge" merge "${shards[@]}" --out "$out/merged")
# shellcheck disable=SC2086
merge=$($sbatch --parsable ${SBATCH_FLAGS:-} --chdir="$PWD" --dependency=afterok:"$array" \
  --job-name=tipforge-merge --output=tipforge-merge-%j.log \
  --wrap="$merge_command; rc=\$?; [ \$rc -eq 4 ] && rc=0; exit \$rc")
echo "$array ${merge%%;*}"
