#!/usr/bin/env bash
# The table of issue 17, re-measured: wall time, best of 3 (hyperfine), each
# azt case beside its floor measured in the same run where that is a
# program here (wc -l, sha256sum). Usage:
#   benchmarks/table.sh [AZT_BINARY] [WORK_DIR]
# Makes its inputs in WORK_DIR (default /tmp/azt_table): 1 M- and 5 M-row
# exponent-form KVH CSV logs (benchmarks/make_kvh_csv.py) and the bundled
# 10-set vertical shaft (seed 1234). Figures: benchmarks/README.md.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
azt="${1:-$here/../build/apps/azt}"
work="${2:-/tmp/azt_table}"
shaft="$here/../examples/scenarios/vertical_shaft.yaml"
mkdir -p "$work"
[ -s "$work/kvh_1M.csv" ] || python3 "$here/make_kvh_csv.py" 1000000 "$work/kvh_1M.csv"
[ -s "$work/kvh_5M.csv" ] || python3 "$here/make_kvh_csv.py" 5000000 "$work/kvh_5M.csv"
[ -s "$work/shaft/campaign.yaml" ] ||
  "$azt" simulate "$shaft" --out "$work/shaft" --seed 1234 > /dev/null
cat /proc/loadavg
hf() { hyperfine -N -w 1 -r 3 --style basic "$@"; }
echo "== 1. azt inspect, 1 M rows, exponent form, against wc -l"
hf "wc -l $work/kvh_1M.csv" "$azt inspect $work/kvh_1M.csv"
echo "== 2. azt process --method batch, 10-set shaft, against sha256sum of the logs"
hf "sha256sum $(echo "$work"/shaft/set*_imu.csv)" \
   "$azt process $work/shaft/campaign.yaml --method batch --json $work/result.json"
echo "== 3. azt allan, 5 M rows, octave tau (reference: allantools oadev 2.73 s)"
hf "$azt allan $work/kvh_5M.csv --json $work/allan.json"
echo "== 4. azt simulate, 10-set shaft, CSV written (reference: gnss-ins-sim ~50 us/sample)"
hf --prepare "rm -rf $work/sim" "$azt simulate $shaft --out $work/sim --seed 1234"
echo "samples: $(grep -h -c '^[0-9]' "$work"/shaft/set*_imu.csv | paste -sd+ | bc)"
cat /proc/loadavg
# Instruction counts (independent of the load) where the machine has
# hardware counters; a VM without them prints "<not supported>".
echo "== instructions (perf stat; all threads)"
count() {
  perf stat -x, -e instructions -- "$@" 2>&1 >/dev/null |
    awk -F, -v what="$*" '/instructions/ {print $1, "instructions:", what}'
}
if command -v perf > /dev/null; then
  count wc -l "$work/kvh_1M.csv"
  count "$azt" inspect "$work/kvh_1M.csv"
  count sha256sum "$work"/shaft/set*_imu.csv
  count "$azt" process "$work/shaft/campaign.yaml" --method batch --json "$work/result.json"
  count "$azt" allan "$work/kvh_5M.csv" --json "$work/allan.json"
  count "$azt" simulate "$shaft" --out "$work/sim" --seed 1234
fi
