#!/usr/bin/env bash
# One `tipforge plan` batch as N shards on one machine with GNU parallel, then merged
# (docs/scale-out.md). Each shard plans every N-th object with one thread; the merged
# OUT/merged/summary.json is what one unsharded run writes.
#
#   plan_parallel.sh N OUT DESIGN OBJECTS_LIST [more tipforge plan flags...]
#
# OBJECTS_LIST is a text file with one mesh path per line (the batch, in order). Environment:
# TIPFORGE (default: tipforge), JOBS (shards run at once, default N), THREADS (per shard, default 1).
set -euo pipefail
tipforge=${TIPFORGE:-tipforge}

if [[ ${1:-} == --one-shard ]]; then  # one shard, as parallel runs it
  shard=$2 n=$3 out=$4 design=$5 list=$6
  shift 6
  mapfile -t objects < "$list"
  set +e
  "$tipforge" -q plan --design "$design" --objects "${objects[@]}" --shard "$shard/$n" \
    --threads "${THREADS:-1}" --out "$out/shard-$shard" "$@"
  rc=$?
  ((rc == 4)) && rc=0  # a pair without a grasp is a result (exit 4), not a failed shard
  exit "$rc"
fi

if (($# < 4)); then
  echo "usage: $0 N OUT DESIGN OBJECTS_LIST [tipforge plan flags...]" >&2
  exit 1
fi
n=$1 out=$2 design=$3 list=$4
shift 4
mkdir -p "$out"
seq 0 $((n - 1)) | parallel --will-cite --halt now,fail=1 -j "${JOBS:-$n}" -q \
  "$0" --one-shard {} "$n" "$out" "$design" "$list" "$@"
shards=()
for ((i = 0; i < n; i++)); do shards+=("$out/shard-$i"); done
set +e
"$tipforge" merge "${shards[@]}" --out "$out/merged"
rc=$?
((rc == 4)) && rc=0
exit "$rc"
