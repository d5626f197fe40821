#!/usr/bin/env bash
# Installs the dependencies, builds azt and runs the whole test suite, each
# test once: the tests labelled "long" (Monte Carlo over hundreds of runs)
# and "gama" (gama-local, built from ../shared/third_party) in an optimised
# build (warnings as errors), all others in a build with AddressSanitizer
# and UndefinedBehaviorSanitizer (warnings as errors). Each build compiles
# only the test executables it runs (AZT_TESTS_IN_ALL=OFF,
# scripts/test-targets.cmake). With AZT_SKIP_SANITIZERS=1 the optimised
# build runs every test. This is what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# Debian's chromium renders report.html in apps.report_html (a real browser:
# A4 PDF and screenshot). Best effort: where it cannot be installed the test
# skips its rendering check with a message. It downloads while the first
# build compiles; the tests wait for it.
chromium_log="$(mktemp)"
chromium_pid=""
if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "test.sh: installing chromium (in the background) for the HTML report rendering test"
  ( { $sudo apt-get update -qq &&
      DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq \
        --no-install-recommends chromium; } >"$chromium_log" 2>&1 ||
      echo "test.sh: chromium could not be installed; apps.report_html skips its rendering check" ) &
  chromium_pid=$!
fi
wait_for_chromium() {
  if [ -n "$chromium_pid" ]; then
    wait "$chromium_pid" || true
    chromium_pid=""
    tail -n 3 "$chromium_log" || true
  fi
}

jobs="${AZT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
export CTEST_OUTPUT_ON_FAILURE=1
sanitizers=1
if [ "${AZT_SKIP_SANITIZERS:-0}" = "1" ]; then sanitizers=0; fi

# configure BUILD_DIR CMAKE_ARGS...: Ninja for a new build tree (it
# compiles a target's sources while the libraries it links are still being
# built, where make waits), the existing generator otherwise.
# With LLVM's linker (Debian package lld) where it is installed: the ~100
# test executables link against the static azt libraries, which takes GNU
# ld about 3 s each under the sanitizers and lld about 1 s.
configure() {
  local dir="$1"
  shift
  local generator=()
  if [ ! -f "$dir/CMakeCache.txt" ] && command -v ninja >/dev/null 2>&1; then
    generator=(-G Ninja)
  fi
  local linker=()
  if command -v ld.lld >/dev/null 2>&1; then
    linker=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld)
  fi
  cmake -S . -B "$dir" "${generator[@]}" "${linker[@]}" "$@" >/dev/null
}

# build_tests BUILD_DIR CTEST_SELECTION...: builds `all` (libraries, azt,
# benchmarks where enabled) and the test executables of that selection.
build_tests() {
  local dir="$1"
  shift
  local select
  select="$(IFS=';'; echo "$*")"
  local targets
  targets="$(cmake -DBUILD_DIR="$dir" "-DSELECT=$select" -P scripts/test-targets.cmake)"
  # shellcheck disable=SC2086 # one target per word
  cmake --build "$dir" -j "$jobs" --target all $targets
}

# Both builds keep line tables only (-g1): enough for file:line in stack
# traces and sanitizer reports, and about a third less compile time than
# full debug information (-g) on the Ceres/Eigen-heavy sources.
echo "== optimised build (-O2, warnings as errors) =="
normal_select=()
if [ "$sanitizers" = "1" ]; then normal_select=(-L "long|gama"); fi
configure build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAZT_WERROR=ON \
  -DAZT_TESTS_IN_ALL=OFF -DAZT_TEST_PCH=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
build_tests build "${normal_select[@]}"
wait_for_chromium
(cd build && ctest -j "$jobs" --timeout 900 "${normal_select[@]}")

echo "== install, then build an example outside the tree against it =="
rm -rf build/install-root build/consumer
cmake --install build --prefix "$PWD/build/install-root" >/dev/null
cmake -S examples/consumer -B build/consumer \
  -DCMAKE_PREFIX_PATH="$PWD/build/install-root" >/dev/null
cmake --build build/consumer -j "$jobs" >/dev/null
build/consumer/azt_consumer

echo "== the library examples (examples/process_campaign, custom_montecarlo) =="
# Built against the installed package like the consumer, then run on a
# small input: one simulated set of the vertical shaft (true BOTTOM
# orientation 112.87654 gon; the batch sigma is ~0.8 mgon for one set), and
# a 3-run Monte Carlo at two values of sigma_AC.
for ex in process_campaign custom_montecarlo; do
  rm -rf "build/examples/$ex"
  cmake -S "examples/$ex" -B "build/examples/$ex" \
    -DCMAKE_PREFIX_PATH="$PWD/build/install-root" >/dev/null
  cmake --build "build/examples/$ex" -j "$jobs" >/dev/null
done
ex_tmp="$(mktemp -d)"
trap 'rm -rf "$ex_tmp" "$chromium_log"' EXIT
build/install-root/bin/azt simulate examples/scenarios/vertical_shaft.yaml \
  --out "$ex_tmp/shaft" --sets 1 >/dev/null
build/examples/process_campaign/azt_process_campaign \
  "$ex_tmp/shaft/campaign.yaml" batch | tee "$ex_tmp/process.txt"
awk '$1 == "BOTTOM" && $3 == "gon" { d = ($2 - 112.87654) * 1000;
       if (d < 0) d = -d; found = 1; if (d > 5) { print "BOTTOM off by " d " mgon"; exit 1 } }
     END { if (!found) { print "no BOTTOM line"; exit 1 } }' "$ex_tmp/process.txt"
test "$(grep -c -- ' -> .*offset .* gon  sigma ' "$ex_tmp/process.txt")" -eq 2
build/examples/custom_montecarlo/azt_custom_montecarlo \
  examples/scenarios/vertical_shaft.yaml --runs 3 --sets 1 --threads 2 \
  --ac_sigma_mgon 0.5,2 | tee "$ex_tmp/mc.txt"
# Two rows (one per sigma_AC), 6 transfers each (3 runs x 2 transfers).
test "$(awk '$2 == 6' "$ex_tmp/mc.txt" | wc -l)" -eq 2

if [ "$sanitizers" = "1" ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build: every test not labelled long or gama =="
  # -O1 keeps the checks (ASan's own advice for reasonable speed) and runs
  # the numeric tests several times faster than -O0. Tests labelled "long"
  # would take hours under the sanitizers; they ran above. gama-local is a
  # third-party tool, tested in the optimised build only.
  configure build-asan -DCMAKE_BUILD_TYPE=Debug -DAZT_WERROR=ON \
    -DAZT_SANITIZE=ON -DAZT_BUILD_BENCHMARKS=OFF -DAZT_TESTS_IN_ALL=OFF \
    -DAZT_TEST_PCH=ON \
    "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1"
  build_tests build-asan -LE long
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest -j "$jobs" --timeout 1800 -LE long)
fi
