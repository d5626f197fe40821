#!/usr/bin/env bash
# Installs the dependencies, builds azt and runs the whole test suite twice:
# a normal build (warnings as errors) and one with AddressSanitizer and
# UndefinedBehaviorSanitizer. This is what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# Debian's chromium renders report.html in apps.report_html (a real browser:
# A4 PDF and screenshot). Best effort: where it cannot be installed the test
# skips its rendering check with a message.
if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  echo "test.sh: installing chromium for the HTML report rendering test"
  { $sudo apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq \
      --no-install-recommends chromium >/dev/null; } ||
    echo "test.sh: chromium could not be installed; apps.report_html skips its rendering check"
fi

jobs="${AZT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
export CTEST_OUTPUT_ON_FAILURE=1

# Both builds keep line tables only (-g1): enough for file:line in stack
# traces and sanitizer reports, and about a third less compile time than
# full debug information (-g) on the Ceres/Eigen-heavy sources.
echo "== normal build =="
scripts/build.sh build -DAZT_WERROR=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
(cd build && ctest -j "$jobs" --timeout 900)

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
trap 'rm -rf "$ex_tmp"' EXIT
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

if [ "${AZT_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build =="
  # -O1 keeps the checks (ASan's own advice for reasonable speed) and runs
  # the numeric tests several times faster than -O0.
  scripts/build.sh build-asan -DAZT_WERROR=ON -DAZT_SANITIZE=ON \
    -DAZT_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Debug \
    "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1"
  # Tests labelled "long" (Monte Carlo over hundreds of runs) run in the
  # normal build only; under the sanitizers they would take hours.
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest -j "$jobs" --timeout 1800 -LE long)
fi
