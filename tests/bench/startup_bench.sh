#!/usr/bin/env bash
# Start-up time of the CLI: runs each command N times (default 20) and prints the median wall time.
# Batch users call the CLI thousands of times, so a command that loads what it does not need shows
# here. Usage: tests/bench/startup_bench.sh BUILD/cli/thrustspace [N]
# Quoted in BENCHMARKS.md; run once by ctest as a smoke (N = 1, no timing asserted).
set -euo pipefail
cli=${1:?usage: startup_bench.sh THRUSTSPACE [N]}
runs=${2:-20}
here=$(cd "$(dirname "$0")/../.." && pwd)
layouts="$here/layouts"
config3="$layouts/ghobadi2020-config3.json"

median_ms() {  # median wall time of "$@" over $runs runs, in milliseconds
  local times=() start end
  for ((i = 0; i < runs; i++)); do
    start=$(date +%s%N)
    "$@" > /dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
    end=$(date +%s%N)
    times+=($(( (end - start) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR] = $1} END {m = (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2; printf "%.1f", m / 1000}'
}

printf '%-58s %10s\n' "command (median of $runs runs)" "wall [ms]"
row() { printf '%-58s %10s\n' "$1" "$(median_ms "${@:2}")"; }
row "--version" "$cli" --version
row "info config3" "$cli" info "$config3"
row "info config3 --json" "$cli" info "$config3" --json
row "info example-bus.gltf (scene: assimp)" "$cli" info "$layouts/example-bus.gltf"
row "ams config3" "$cli" ams "$config3"
row "redundancy config3" "$cli" redundancy "$config3"
row "audit config3" "$cli" audit "$config3"
row "alloc config3 --allocator lp" "$cli" alloc "$config3" --allocator lp --torque=0.1,0,0
row "mission-size" "$cli" mission-size --dimensions 3 --duration 400 --failure-rate 1e-4 --target 0.995
row "reliability config3" "$cli" reliability "$config3"
row "optimize --help (pagmo2)" "$cli" optimize --help
row "render --help" "$cli" render --help
