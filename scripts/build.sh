#!/usr/bin/env bash
# Configures and builds azt. Usage: scripts/build.sh [BUILD_DIR] [cmake args]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"
shift || true
jobs="${AZT_JOBS:-$(nproc 2>/dev/null || echo 2)}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$build_dir" -j "$jobs"
