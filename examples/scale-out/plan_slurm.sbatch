#!/usr/bin/env bash
# One shard of a `tipforge plan` batch as a task of a Slurm job array (docs/scale-out.md): task
# SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT plans every N-th object. plan_slurm.sh submits
# the array and the merge after it.
#
#   sbatch --array=0-$((N - 1)) plan_slurm.sbatch OUT DESIGN OBJECTS_LIST [tipforge plan flags...]
#
#SBATCH --job-name=tipforge-plan
#SBATCH --cpus-per-task=1
#SBATCH --output=tipforge-plan-%A_%a.log
set -euo pipefail
out=$1 design=$2 list=$3
shift 3
i=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N)}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=0-N)}
mapfile -t objects < "$list"
set +e
"${TIPFORGE:-tipforge}" -q plan --design "$design" --objects "${objects[@]}" --shard "$i/$n" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard-$i" "$@"
rc=$?
((rc == 4)) && rc=0  # a pair without a grasp is a result (exit 4), not a failed task
exit "$rc"
