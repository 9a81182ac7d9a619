#!/usr/bin/env bash
# Sanitizers and fuzzing (docs/robustness.md). Installs clang and its sanitizer runtimes when they
# are missing, then
#   asan: the whole test suite (OpenCL on PoCL included) under AddressSanitizer + UBSan, leaks on;
#   tsan: the CPU tests (thread pool, every kernel, the concurrency tests) under ThreadSanitizer,
#         in a build without OpenCL;
#   fuzz: every tests/fuzz/fuzz_* harness for PARVIS_FUZZ_SECONDS (default 10) on a copy of its corpus.
# Any finding fails the script. Usage: bash .ci/robustness.sh [asan] [tsan] [fuzz] (default: all).
#
# To stay inside CI's time, the ASan tests and the fuzzers share one build: the asan preset plus
# coverage instrumentation (-fsanitize=fuzzer-no-link, which only adds counters the tests ignore)
# and PARVIS_BUILD_FUZZERS=ON. The fuzz preset builds the same harnesses on their own.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
steps=("$@")
((${#steps[@]})) || steps=(asan tsan fuzz)
jobs="${PARVIS_JOBS:-$(nproc)}"  # PARVIS_JOBS=1 on a shared machine
# 10 s each keeps CI near its time budget with 18 harnesses; a fixed seed (below) makes the same
# inputs run every time, and PARVIS_FUZZ_SECONDS=600 is the setting for fuzzing by hand.
fuzz_seconds="${PARVIS_FUZZ_SECONDS:-10}"
# A fixed seed makes CI's fuzzing repeatable: the same tree tries the same inputs in the same order,
# so a CI verdict does not depend on luck and a finding reproduces. PARVIS_FUZZ_SEED=0 picks a new
# seed each run, for fuzzing by hand.
fuzz_seed="${PARVIS_FUZZ_SEED:-1}"
# Rendering-only sequence tests that the sanitizer runs leave out (see run_asan).
rendered_sequences='SimSequence.EveryTrackedObjectIsInView:SimSequence.PassBehindRobotHidesTheBallForAboutOneSecond'
rendered_sequences+=':SimSequence.EverySequenceInColourAtAFewFrames:SimSequence.OneFullColourFrameTime'
start_all=$SECONDS

packages=(cmake make clang libclang-rt-14-dev llvm pkg-config libopencv-dev libeigen3-dev libtbb-dev
  ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers pocl-opencl-icd libgtest-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "robustness: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
export CC=clang CXX=clang++

data_option=()
[ -d "$root/../shared/data" ] && data_option=("-DPARVIS_DATA_DIR=$(cd "$root/../shared/data" && pwd)")

# Sanitizer settings: every finding is fatal and printed with a symbolised stack.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:detect_invalid_pointer_pairs=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# use_tls=0: clang 14's LeakSanitizer crashes ("Tracer caught signal 11") walking the dynamic TLS of
# PoCL's threads on glibc 2.36; not scanning TLS as roots can only add reports, never hide a leak.
export LSAN_OPTIONS="use_tls=0:suppressions=$root/tests/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="suppressions=$root/tests/tsan.supp:halt_on_error=1:second_deadlock_stack=1:history_size=4"
export OMP_NUM_THREADS=1
# 4 threads x 25 frames per concurrency test under the (5-15x slower) sanitizers; 100 by default.
export PARVIS_CONCURRENCY_FRAMES="${PARVIS_CONCURRENCY_FRAMES:-25}"

configure() {  # build-dir, then cmake arguments
  local dir="$1"
  shift
  mkdir -p "$dir"
  cmake "$@" "${data_option[@]}" > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log"; exit 1; }
}

timed() {  # label, then the command
  local label="$1" t0=$SECONDS
  shift
  "$@"
  echo "robustness: $label took $((SECONDS - t0)) s"
}

asan_dir="$root/build-asan"
asan_flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -fsanitize=fuzzer-no-link"
asan_built=0
build_asan() {
  ((asan_built)) && return
  configure "$asan_dir" --preset asan -DCMAKE_CXX_FLAGS="$asan_flags" -DPARVIS_BUILD_FUZZERS=ON
  timed "asan build" cmake --build "$asan_dir" -j "$jobs"
  asan_built=1
}

run_asan() {
  build_asan
  echo "robustness: test suite under ASan + UBSan"
  # One process per core, each a GTest shard: a process per test cost 0.3 s of start-up each under
  # ASan, and one long process also lets LeakSanitizer see what outlives a single test. A finding
  # follows the "[ RUN ]" line of its test in the shard's log.
  # PaperExperiments, SimNoise and TrackingEval are statistics over many rendered frames through code
  # the other simulator, perception and tracker tests run once each; under ASan the first two took 3
  # of CI's minutes, and TrackingEval renders 546 full frames (the trackers' own tests, the
  # sequences' tests and fuzz_ball_tracker run here). The four SimSequence tests that render whole
  # sequences only check where the built-in scenes put their objects; the renderer they use is run
  # under both sanitizers by SimGeometry and SimDeterminism (they cost 41 s under TSan).
  local t0=$SECONDS logs pids=() failed=0 shard
  logs="$(mktemp -d)"
  for ((shard = 0; shard < jobs; shard++)); do
    GTEST_TOTAL_SHARDS="$jobs" GTEST_SHARD_INDEX="$shard" "$asan_dir/tests/parvis_tests" \
      --gtest_filter="-PaperExperiments.*:SimNoise.*:TrackingEval.*:$rendered_sequences" > "$logs/shard$shard.log" 2>&1 &
    pids+=($!)
  done
  for ((shard = 0; shard < jobs; shard++)); do
    if wait "${pids[$shard]}"; then
      grep -E '^\[  PASSED  \]|^\[  SKIPPED \] [0-9]' "$logs/shard$shard.log" | sed "s/^/robustness: shard $shard: /"
    else
      echo "robustness: ASan shard $shard FAILED; the end of its log:" >&2
      tail -n 80 "$logs/shard$shard.log" >&2
      failed=1
    fi
  done
  rm -rf "$logs"
  ((failed)) && exit 1
  # The tests that are not GTest cases (the oracles' self-checks).
  (cd "$asan_dir" && ctest --output-on-failure -j "$jobs" -R 'OracleSelfTest$')
  echo "robustness: asan tests took $((SECONDS - t0)) s"
}

run_tsan() {
  local dir="$root/build-tsan"
  configure "$dir" --preset tsan
  timed "tsan build" cmake --build "$dir" -j "$jobs" --target parvis_tests
  echo "robustness: CPU tests under ThreadSanitizer"
  # The tsan preset builds without OpenCL: PoCL's pthreads and its LLVM JIT are not instrumented
  # (docs/robustness.md). So CI also builds and tests PARVIS_WITH_OPENCL=OFF here.
  # The memory tests skip themselves (no operator new replacement under sanitizers). Three
  # registration tests that only vary scenes and formats over the same threaded code are left out
  # for time (35 of 113 s); docs/robustness.md says which registration tests still run.
  local slow_variants='RegistrationTest.MatchesOracleOnSyntheticScenes/*:RegistrationTest.U16DepthAndEveryColourFormat/*'
  slow_variants+=':RegistrationTest.FusedClassMaskEqualsLutOnRegisteredColour/*'
  timed "tsan tests" "$dir/tests/parvis_tests" \
    --gtest_filter="-*RealData*:SimNoise.*:PaperExperiments.*:TrackingEval.*:$rendered_sequences:$slow_variants"
}

run_fuzz() {
  build_asan
  local work findings
  work="$(mktemp -d)"
  findings="$root/build-asan/fuzz-findings"
  mkdir -p "$findings"
  echo "robustness: fuzzing each harness for $fuzz_seconds s"
  local fuzzers=() pids=() failed=0
  for source in tests/fuzz/fuzz_*.cpp; do fuzzers+=("$(basename "$source" .cpp)"); done
  # One fuzzer per core at a time; each writes its own log.
  local i=0
  for name in "${fuzzers[@]}"; do
    mkdir -p "$work/$name"
    [ -d "tests/fuzz/corpus/$name" ] && cp -r "tests/fuzz/corpus/$name/." "$work/$name/"
    (
      cd "$work"
      # Leaks are checked at exit of each run (-detect_leaks=1 is libFuzzer's default with ASan).
      "$asan_dir/tests/fuzz/$name" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
        -artifact_prefix="$findings/$name-" -print_final_stats=1 "$work/$name" > "$work/$name.log" 2>&1
    ) &
    pids+=($!)
    i=$((i + 1))
    if ((i % jobs == 0)); then
      for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
      pids=()
    fi
  done
  for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
  for name in "${fuzzers[@]}"; do
    local runs
    runs="$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$work/$name.log" | grep -Eo '[0-9]+$' || echo '?')"
    if grep -qE 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)|runtime error|SUMMARY: ' \
      "$work/$name.log"; then
      echo "robustness: $name FOUND A PROBLEM ($runs runs); log:" >&2
      tail -n 60 "$work/$name.log" >&2
      failed=1
    else
      echo "robustness: $name: $runs runs, no finding"
    fi
  done
  rm -rf "$work"
  if ((failed)); then
    echo "robustness: fuzzing failed; reproducers in $findings" >&2
    exit 1
  fi
}

for step in "${steps[@]}"; do
  case "$step" in
    asan) run_asan ;;
    tsan) run_tsan ;;
    fuzz) run_fuzz ;;
    *) echo "usage: bash .ci/robustness.sh [asan] [tsan] [fuzz]" >&2; exit 2 ;;
  esac
done
echo "robustness: all checks passed in $((SECONDS - start_all)) s"
