#!/usr/bin/env bash
# The table of issue 17, re-measured: wall time, best of 3 (hyperfine), each
# azt case beside its floor measured in the same run where that is a
# program here (wc -l, sha256sum); prints a markdown table at the end.
# Usage:
#   benchmarks/table.sh [AZT_BINARY] [WORK_DIR]
# Makes its inputs in WORK_DIR (default /tmp/azt_table): 1 M- and 5 M-row
# exponent-form KVH CSV logs (benchmarks/make_kvh_csv.py) and the bundled
# 10-set vertical shaft (seed 1234). AZT_TABLE_RUNS (default 3) sets the
# runs per command; AZT_TABLE_CALLGRIND=1 adds instruction counts
# (callgrind, all threads; independent of the load, a few minutes) of
# azt inspect on 100 000 rows, azt allan on 500 000 rows and azt simulate
# of one shaft set. Figures: benchmarks/README.md.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
azt="${1:-$here/../build/apps/azt}"
work="${2:-/tmp/azt_table}"
runs="${AZT_TABLE_RUNS:-3}"
shaft="$here/../examples/scenarios/vertical_shaft.yaml"
mkdir -p "$work"
[ -s "$work/kvh_1M.csv" ] || python3 "$here/make_kvh_csv.py" 1000000 "$work/kvh_1M.csv"
[ -s "$work/kvh_5M.csv" ] || python3 "$here/make_kvh_csv.py" 5000000 "$work/kvh_5M.csv"
[ -s "$work/shaft/campaign.yaml" ] ||
  "$azt" simulate "$shaft" --out "$work/shaft" --seed 1234 > /dev/null
samples=$(grep -h -c '^[0-9]' "$work"/shaft/set*_imu.csv | paste -sd+ | bc)
# The page cache warm for every input (the floors read them too).
cat "$work"/kvh_1M.csv "$work"/kvh_5M.csv "$work"/shaft/* > /dev/null
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
# hf NAME COMMAND...: hyperfine, best of $runs after one warm-up, the
# figures in $work/hf_NAME.json.
hf() {
  local name="$1"
  shift
  hyperfine -N -w 1 -r "$runs" --style basic --export-json "$work/hf_$name.json" "$@"
}
echo "== 1. azt inspect, 1 M rows, exponent form, against wc -l"
hf inspect "wc -l $work/kvh_1M.csv" "$azt inspect $work/kvh_1M.csv"
echo "== 2. azt process --method batch, 10-set shaft, against sha256sum of the logs"
hf batch "sha256sum $(echo "$work"/shaft/set*_imu.csv)" \
   "$azt process $work/shaft/campaign.yaml --method batch --json $work/result.json"
echo "== 3. azt allan, 5 M rows, octave tau (reference: allantools oadev 2.73 s)"
hf allan "$azt allan $work/kvh_5M.csv --json $work/allan.json"
echo "== 4. azt simulate, 10-set shaft, CSV written (reference: gnss-ins-sim ~50 us/sample)"
hf simulate --prepare "rm -rf $work/sim" "$azt simulate $shaft --out $work/sim --seed 1234"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

echo
echo "Load average before / after: $load_before / $load_after; $(nproc) cores;" \
     "azt: $azt; wall = minimum of $runs runs, CPU = mean user + system."
echo
python3 - "$work" "$samples" <<'PY'
import json, sys
work, samples = sys.argv[1], int(sys.argv[2])
def runs(name):
    return json.load(open(f"{work}/hf_{name}.json"))["results"]
def wall(r):
    return min(r["times"])
def cpu(r):
    return r["user"] + r["system"]
rows = []
inspect_floor, inspect = runs("inspect")
batch_floor, batch = runs("batch")
(allan,) = runs("allan")
(simulate,) = runs("simulate")
print("| work | azt wall | azt CPU | floor / peer | ratio | aim |")
print("|---|---|---|---|---|---|")
print(f"| `azt inspect`, 1 M rows `%.9e` | {wall(inspect):.3f} s | {cpu(inspect):.3f} s "
      f"| `wc -l` {wall(inspect_floor):.4f} s | {wall(inspect) / wall(inspect_floor):.1f} x | <= 3 x |")
print(f"| `azt process --method batch`, 10-set shaft | {wall(batch):.3f} s | {cpu(batch):.3f} s "
      f"| `sha256sum` {wall(batch_floor):.3f} s | {wall(batch) / wall(batch_floor):.1f} x | <= 4.5 x |")
print(f"| `azt allan`, 5 M rows, octave tau | {wall(allan):.3f} s | {cpu(allan):.3f} s "
      f"| allantools 2.73 s (issue) | {2.73 / wall(allan):.2f} x faster | >= 5 x (0.55 s) |")
us = wall(simulate) / samples * 1e6
print(f"| `azt simulate`, 10-set shaft ({samples} samples), CSV | {wall(simulate):.3f} s "
      f"= {us:.2f} us/sample | {cpu(simulate):.3f} s | gnss-ins-sim ~50 us/sample (issue) "
      f"| {50.0 / us:.0f} x faster | >= 150 x (0.33 us) |")
PY

if [ "${AZT_TABLE_CALLGRIND:-0}" = 1 ]; then
  echo
  echo "== instructions (callgrind, all threads)"
  head -100004 "$work/kvh_1M.csv" > "$work/kvh_100k.csv"
  head -500004 "$work/kvh_5M.csv" > "$work/kvh_500k.csv"
  count() {
    local what="$1"
    shift
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
      awk -v what="$what" '/refs:/ {gsub(",", "", $NF); printf "| %s | %.1f M |\n", what, $NF / 1e6}'
  }
  echo "| work | instructions |"
  echo "|---|---|"
  count "azt inspect, 100 000 rows" "$azt" inspect "$work/kvh_100k.csv"
  count "azt allan, 500 000 rows" "$azt" allan "$work/kvh_500k.csv" --json "$work/allan_500k.json"
  rm -rf "$work/sim1"
  count "azt simulate --sets 1 (69 001 samples)" "$azt" simulate "$shaft" --sets 1 --out "$work/sim1" --seed 1234
fi
