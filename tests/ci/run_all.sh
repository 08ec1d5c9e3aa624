#!/usr/bin/env bash
# Every check, in the order README (b) and .ci/run promise them, with the wall time of each stage:
#   1. Release build of everything (libraries, CLI, tests, benchmarks) and the whole Release suite
#      (the benchmarks run once, briefly, as smoke tests; the installed package is built against);
#   2. the render library compiled without OSMesa (a promised configuration: 3-D figures off);
#   3. one clang build with AddressSanitizer + UndefinedBehaviorSanitizer and libFuzzer coverage,
#      running the suites that exercise the code under attack (loaders, geometry, audit, the CLI
#      and its bad-input catalogue, allocators; the long closed-loop runs stay in the Release
#      suite: label "long"), then a short smoke of each libFuzzer target.
# Needs the packages of README (b). Usage: tests/ci/run_all.sh  (from anywhere; builds in build*/)
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc)
fuzz_seconds=${THRUSTSPACE_FUZZ_SECONDS:-15}
stages=()
start_all=$(date +%s)
stage() {  # stage NAME COMMAND...: runs it, records its wall time
  local name=$1 start end
  shift
  echo "=== stage: $name"
  start=$(date +%s)
  "$@"
  end=$(date +%s)
  stages+=("$(printf '%-34s %5d s' "$name" $((end - start)))")
  echo "=== stage: $name done in $((end - start)) s"
}

lsan="suppressions=$PWD/tests/lsan.supp"

release_build() {
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DTHRUSTSPACE_BUILD_TESTS=ON \
        -DTHRUSTSPACE_BUILD_BENCHMARKS=ON
  cmake --build build -j"$jobs"
}
release_tests() { ctest --test-dir build --output-on-failure -j"$jobs"; }
no_osmesa() {
  # The configuration without OSMesa compiles: its only difference is in the render library (the
  # factory's "no OSMesa" branch, no plugin), whose objects are built here, one target's worth.
  # That such a build refuses 3-D figures with the reason is what the render tests skip to say.
  cmake -S . -B build-no-osmesa -G Ninja -DCMAKE_BUILD_TYPE=Release -DTHRUSTSPACE_WITH_OSMESA=OFF \
        -DTHRUSTSPACE_BUILD_TESTS=OFF > /dev/null
  if grep -q "libthrustspace_osmesa" build-no-osmesa/build.ninja; then
    echo "no-OSMesa configuration still builds the OSMesa plugin" >&2
    return 1
  fi
  local objects
  objects=$(cd build-no-osmesa && ninja -t targets all | grep -o '^render/CMakeFiles/thrustspace_render.dir/[^:]*\.o')
  [ -n "$objects" ]
  (cd build-no-osmesa && ninja $objects)
}

sanitizer_build() {
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
        -DTHRUSTSPACE_FUZZ=ON -DTHRUSTSPACE_BUILD_BENCHMARKS=OFF
  cmake --build build-asan -j"$jobs"
}
sanitizer_tests() {
  # LP_NUM_THREADS=0: llvmpipe (OSMesa) rasterizes in the calling thread. With its worker threads
  # alive at exit, LeakSanitizer's stop-the-world tracer sometimes crashed ("Tracer caught signal
  # 11 ... LeakSanitizer has encountered a fatal error", exit 1 of a `render` that was fine).
  LP_NUM_THREADS=0 LSAN_OPTIONS=$lsan UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE long
}
fuzz_smoke() {
  # target and its seed folders (tests/fuzz/README.md); one libFuzzer process per core at a time,
  # each with its log, all waited for (a crash fails the stage and prints its log).
  local -a targets=("layout_json_fuzzer layouts" "scene_fuzzer tests/fuzz/scene-seeds"
                    "scenario_fuzzer alloc/sim/scenarios tests/fuzz/scenario-seeds" "fail_expression_fuzzer tests/fuzz/fail-seeds"
                    "formats_fuzzer tests/data/formats")
  local entry target seeds failed=0
  local -a running=()
  run_fuzzer() {
    mkdir -p "build-asan/corpus/$1"
    LSAN_OPTIONS=$lsan "build-asan/tests/fuzz/$1" -max_total_time="$fuzz_seconds" \
      "build-asan/corpus/$1" "${@:2}" > "build-asan/fuzz-$1.log" 2>&1
  }
  finish() {  # wait for one running target; report it
    local name=$1 pid=$2
    if wait "$pid"; then
      echo "fuzz smoke: $name: $(grep -Eo 'Done [0-9]+ runs in [0-9]+ second\(s\)' "build-asan/fuzz-$name.log" || echo done)"
    else
      echo "fuzz smoke: $name FAILED:" >&2
      cat "build-asan/fuzz-$name.log" >&2
      failed=1
    fi
  }
  for entry in "${targets[@]}"; do
    read -r target seeds <<< "$entry"
    # shellcheck disable=SC2086
    run_fuzzer "$target" $seeds &
    running+=("$target $!")
    if [ "${#running[@]}" -ge "$jobs" ]; then
      finish ${running[0]}
      running=("${running[@]:1}")
    fi
  done
  for entry in "${running[@]}"; do finish $entry; done
  return "$failed"
}

stage "release build" release_build
stage "release tests" release_tests
stage "no-OSMesa CLI" no_osmesa
stage "sanitizer+fuzz build (clang)" sanitizer_build
stage "sanitizer tests" sanitizer_tests
stage "fuzz smoke (${fuzz_seconds} s per target)" fuzz_smoke

echo
echo "stage times (wall):"
printf '  %s\n' "${stages[@]}"
echo "  $(printf '%-34s %5d s' total $(( $(date +%s) - start_all )))"
