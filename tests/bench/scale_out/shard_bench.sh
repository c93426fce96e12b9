#!/usr/bin/env bash
# The sharding figure of docs/benchmarks.md (issue 14: 2 shards x 1 thread within 1.05x of one
# 2-thread batch): plans the objects of OBJECTS_LIST once as one batch with --threads 2, then as
# 2 shards with --threads 1 at the same time plus `tipforge merge`, printing wall and CPU of each
# and the load. Compare the results with compare_results.py.
#
#   shard_bench.sh TIPFORGE DESIGN OBJECTS_LIST OUT
#
# make_objects.py writes a 100-object list from ../shared/data's YCB meshes.
set -u
if (($# != 4)); then
  echo "usage: $0 TIPFORGE DESIGN OBJECTS_LIST OUT" >&2
  exit 1
fi
T=$1 D=$2 R=$4
rm -rf "$R"
mkdir -p "$R"
mapfile -t objs < "$3"
echo "load before A: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -f "A wall %e user %U sys %S maxrss %M" nice -n 5 "$T" -q plan --design "$D" --objects "${objs[@]}" --unit m --threads 2 --out "$R/A" > "$R/A.out" 2> "$R/A.err"
tail -1 "$R/A.err"
echo "load before B: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s.%N)
for i in 0 1; do
  /usr/bin/time -f "B$i wall %e user %U sys %S maxrss %M" nice -n 5 "$T" -q plan --design "$D" --objects "${objs[@]}" --unit m --threads 1 --shard $i/2 --out "$R/shard-$i" > "$R/B$i.out" 2> "$R/B$i.err" &
done
wait
/usr/bin/time -f "merge wall %e user %U sys %S" "$T" -q merge "$R/shard-0" "$R/shard-1" --out "$R/merged" > "$R/merge.out" 2> "$R/merge.err"
end=$(date +%s.%N)
tail -1 "$R/B0.err"; tail -1 "$R/B1.err"; tail -1 "$R/merge.err"
echo "B wall (both shards and merge) $(awk "BEGIN { print $end - $start }")"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
