#!/usr/bin/env bash
# Lists the longest functions of the libraries and the CLI (lines from the
# signature to the closing brace, lambdas counted inside their function), as
# Universal Ctags sees them. Usage: scripts/function-lengths.sh [N] [dirs...]
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-20}"
shift || true
dirs=("$@")
if [ "${#dirs[@]}" -eq 0 ]; then dirs=(models io estimator sim apps); fi
find "${dirs[@]}" -name '*.cc' -o -name '*.h' | sort |
  xargs ctags --c++-kinds=f --fields=+ne --extras=-F -o - |
  awk -F'\t' '$4 == "f" {
      start = ""; end = ""
      for (i = 5; i <= NF; ++i) {
        if ($i ~ /^line:/) start = substr($i, 6)
        if ($i ~ /^end:/) end = substr($i, 5)
        if ($i ~ /^function:/) nested = 1
      }
      if (start != "" && end != "" && $1 !~ /^__anon/)
        printf "%5d  %s:%s  %s\n", end - start + 1, $2, start, $1
    }' | sort -rn | head -n "$n"
