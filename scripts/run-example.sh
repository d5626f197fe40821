#!/usr/bin/env bash
# Installs the dependencies, builds azt and runs the main job on the bundled
# example: the paper's HIL elevator-shaft campaign (10 sets, top - bottom -
# top) is simulated from examples/scenarios/vertical_shaft.yaml, then
# processed; the report, JSON, covariance export and plots land in
# out/elevator/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
echo "run-example: 1/4 checking the build dependencies (Debian packages)"
scripts/install-deps.sh
# Only the azt command is built here (its libraries, no tests or
# benchmarks: scripts/test.sh builds those); the compiler's progress is
# shown as it goes.
jobs="${AZT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
echo "run-example: 2/4 configuring and building the 'azt' command in build/" \
  "($jobs parallel jobs; minutes the first time, seconds after)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$jobs" --target azt
azt=build/apps/azt
out=out/elevator
rm -rf "$out"
echo "run-example: 3/4 simulating the paper's elevator-shaft campaign into $out/"
"$azt" simulate examples/scenarios/vertical_shaft.yaml --out "$out"
# Exit status 3: the results are written but a model test rejected them
# (the status at the top of report.txt says why); 1 and 2 write nothing.
status=0
echo "run-example: 4/4 processing $out/campaign.yaml into $out/report/"
"$azt" process "$out/campaign.yaml" --out "$out/report" || status=$?
if [ "$status" -eq 3 ]; then
  echo
  echo "azt: MODEL REJECTED: the results in $out/report/ are written but a"
  echo "     model test rejected them; see the status at the top of"
  echo "     $out/report/report.txt."
  exit 3
elif [ "$status" -ne 0 ]; then
  exit "$status"
fi
echo
echo "azt: the report is in $out/report/ (report.txt, result.json, the"
echo "     covariance export covariance.csv/.json, plots as PNG and SVG);"
echo "     the simulation's truth is $out/truth.json."
