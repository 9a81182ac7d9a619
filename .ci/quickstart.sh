#!/usr/bin/env bash
# The README's Quick start. Installs whatever Debian/Ubuntu packages are missing, builds, then
#   demo: runs the detection demo on its built-in scene (pictures go to $PARVIS_OUT, default .)
#   test: runs the whole test suite, builds a downstream project against the installed package and
#         as a subdirectory, checks that the benchmarks build and start, then runs the test suite
#         again under the sanitizers and every fuzzer (.ci/robustness.sh; PARVIS_SANITIZERS=0
#         skips that part on a laptop).
set -euo pipefail
mode="${1:-}"
case "$mode" in demo | test) ;; *) echo "usage: bash .ci/quickstart.sh demo|test" >&2; exit 2 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

packages=(cmake make g++ pkg-config libopencv-dev libeigen3-dev libtbb-dev ocl-icd-opencl-dev
  opencl-c-headers opencl-clhpp-headers pocl-opencl-icd libgtest-dev libbenchmark-dev nlohmann-json3-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "quickstart: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc)"
data_option=()
# The real test data sits beside the checkout as ../shared/data when it is there.
[ -d "$root/../shared/data" ] && data_option=("-DPARVIS_DATA_DIR=$(cd "$root/../shared/data" && pwd)")
build="$root/build"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${data_option[@]}" > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
if [ "$mode" = demo ]; then
  # The library and the demo only: the tests and benchmarks are the test command's.
  cmake --build "$build" -j "$jobs" --target parvis_demo
  "$build/examples/parvis_demo" --backend "${PARVIS_BACKEND:-auto}" --out "${PARVIS_OUT:-.}"
  exit 0
fi
t0=$SECONDS
cmake --build "$build" -j "$jobs"
echo "quickstart: build took $((SECONDS - t0)) s"

# OpenCL tests run on PoCL and must not be skipped: no device is a failure, said plainly.
if ! "$build/tests/parvis_tests" --gtest_filter='ExecutorSelection.OpenClDevicesByIndexTypeAndName' > /dev/null 2>&1; then
  echo "quickstart: no usable OpenCL device (PoCL missing?): the OpenCL tests will fail" >&2
fi
t0=$SECONDS
(cd "$build" && ctest --output-on-failure -j "$jobs")
echo "quickstart: ctest took $((SECONDS - t0)) s"
t0=$SECONDS

echo "quickstart: downstream project against the installed package"
prefix="$build/install"
cmake --install "$build" --prefix "$prefix" > /dev/null
cmake -S "$root/tests/downstream" -B "$build/downstream-installed" -DCMAKE_PREFIX_PATH="$prefix" > /dev/null
cmake --build "$build/downstream-installed" -j "$jobs" > /dev/null
"$build/downstream-installed/downstream"
"$build/downstream-installed/downstream_sim"
echo "quickstart: downstream build with pkg-config, and the installed tools and licence"
pc=(env PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config)
# shellcheck disable=SC2046 # pkg-config's output is a list of flags
c++ -o "$build/downstream-pkgconfig" "$root/tests/downstream/main.cpp" $("${pc[@]}" --cflags --libs parvis)
"$build/downstream-pkgconfig"
# shellcheck disable=SC2046
c++ -o "$build/downstream-pkgconfig-sim" "$root/tests/downstream/main_sim.cpp" $("${pc[@]}" --cflags --libs parvis-sim)
"$build/downstream-pkgconfig-sim"
[ -f "$prefix/share/doc/parvis/LICENSE" ] || { echo "quickstart: LICENSE is not installed" >&2; exit 1; }
for tool in parvis_demo parvis_lut; do
  "$prefix/bin/$tool" --help > /dev/null || { echo "quickstart: $tool is not installed or fails --help" >&2; exit 1; }
done
echo "quickstart: downstream project with parvis as a subdirectory"
# A Debug build: this proves the CMake integration, and compiles in 20 s less than Release.
cmake -S "$root/tests/downstream" -B "$build/downstream-subdir" -DCMAKE_BUILD_TYPE=Debug -DPARVIS_SOURCE_DIR="$root" > /dev/null
cmake --build "$build/downstream-subdir" -j "$jobs" > /dev/null
"$build/downstream-subdir/downstream"
"$build/downstream-subdir/downstream_sim"

echo "quickstart: benchmarks start"
PARVIS_BENCH_BACKENDS=cpu "$build/bench/parvis_bench" --benchmark_filter='lut_segment/cpu/512x424' --benchmark_min_time=0.01 > /dev/null
echo "quickstart: downstream checks and benchmark start took $((SECONDS - t0)) s"
if [ "${PARVIS_SANITIZERS:-1}" != 0 ]; then
  bash "$root/.ci/robustness.sh"
fi
echo "quickstart: all tests passed"
