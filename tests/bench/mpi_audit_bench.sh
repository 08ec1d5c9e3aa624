#!/usr/bin/env bash
# audit --mpi speed-up (issue 24): a full audit of a generic N-thruster layout (default 30: 2^30
# subsets) on 1 rank and on 2 ranks, one thread each, in the same run; prints the wall times, the
# speed-up, the per-subset cost and the bytes of results that reached rank 0.
#   tests/bench/mpi_audit_bench.sh build/cli/thrustspace [N]
set -euo pipefail
cli=$1
n=${2:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A generic geometric layout: n jets at seeded random points of a 1 m box, random directions.
python3 - "$n" > "$work/generic.json" <<'PY'
import json, math, random, sys
n = int(sys.argv[1]); rng = random.Random(30)
jets = []
for i in range(n):
    d = [rng.gauss(0, 1) for _ in range(3)]
    jets.append({"id": str(i + 1), "position_m": [round(rng.uniform(-0.5, 0.5), 6) for _ in range(3)],
                 "direction": [round(x / math.sqrt(sum(y * y for y in d)), 9) for x in d],
                 "max_thrust_N": 1.0})
print(json.dumps({"format": "thrustspace-layout/1", "name": f"generic-{n}", "thrusters": jets}))
PY
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 THRUSTSPACE_MPI_STATS=1
run() {  # ranks -> seconds (wall), output kept for the comparison
  local start end
  start=$(date +%s.%N)
  mpirun --oversubscribe -np "$1" "$cli" audit "$work/generic.json" --mpi --threads 1 --json \
    > "$work/out-$1.json" 2> "$work/err-$1.txt"
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }' 
}
# Baseline of the same run: one process, 1 and 2 threads (how far this machine's two cores scale
# this kernel at all).
plain() {
  local start end
  start=$(date +%s.%N)
  "$cli" audit "$work/generic.json" --threads "$1" --json > "$work/plain-$1.json"
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }'
}
if [ "${SKIP_THREADS:-0}" = 1 ]; then
  "$cli" audit "$work/generic.json" --threads 1 --json > "$work/plain-1.json"
  t1=nan t2=nan
else
  t1=$(plain 1)
  t2=$(plain 2)
fi
one=$(run 1)
two=$(run 2)
cmp -s "$work/plain-1.json" "$work/out-1.json" || { echo "--mpi differs from one process" >&2; exit 1; }
cmp -s "$work/out-1.json" "$work/out-2.json" || { echo "outputs differ" >&2; exit 1; }
subsets=$((1 << n))
echo "generic $n-thruster layout, full audit: $subsets subsets, one thread per rank"
awk -v t1="$t1" -v t2="$t2" 'BEGIN {
  printf "  one process, 1 thread : %8.2f s\n  one process, 2 threads: %8.2f s  speed-up %.2fx\n", t1, t2, t1 / t2 }'
awk -v one="$one" -v two="$two" -v s="$subsets" 'BEGIN {
  printf "  1 rank : %8.2f s  (%.1f ns per subset)\n", one, one * 1e9 / s
  printf "  2 ranks: %8.2f s  speed-up %.2fx\n", two, one / two }' 
sed 's/^/  /' "$work/err-1.txt" "$work/err-2.txt"
