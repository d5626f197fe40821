#!/usr/bin/env bash
# Builds GNU Gama's gama-local (GPL-3, a test tool that is never linked into
# azt) once per build tree, for the tests that merge azt's gama-local.xml
# export into small networks (tests/estimator/gama_local_test.cc).
#
# Usage: scripts/build-gama-local.sh TARBALL OUT_DIR
#   TARBALL  the GNU Gama 2.03 sources (../shared/third_party/gnu-gama-2.03.tar.gz
#            beside the source tree)
#   OUT_DIR  where OUT_DIR/gama-local is placed
#
# Where TARBALL is absent the script says so and exits 0: the tests then
# skip with a message. When OUT_DIR/gama-local exists already it does
# nothing (one build per build tree). Only the gama-local target is built
# (2-4 minutes on 2 cores), with AZT_JOBS jobs (default 2), under nice.
set -euo pipefail
tarball="$1"
out_dir="$2"
if [ -x "$out_dir/gama-local" ]; then
  echo "build-gama-local: $out_dir/gama-local exists, not rebuilt"
  exit 0
fi
if [ ! -f "$tarball" ]; then
  echo "build-gama-local: $tarball not found; the gama-local tests skip"
  exit 0
fi
jobs="${AZT_JOBS:-2}"
work="$out_dir/work"
rm -rf "$work"
mkdir -p "$work"
tar xzf "$tarball" -C "$work"
src="$(find "$work" -mindepth 1 -maxdepth 1 -type d | head -n 1)"
start=$(date +%s)
# The compiler launcher of the azt build (ccache) is not passed on: this is
# a separate project with its own cache-free build.
# Without optimisation: the tests adjust networks of a few points, where
# gama-local's speed does not matter, and -O0 compiles in about a third of
# the CPU time of its default -O3 (CI builds it once per run).
cmake -S "$src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -DNDEBUG" "-DCMAKE_C_FLAGS_RELEASE=-O0 -DNDEBUG" \
  >/dev/null
nice cmake --build "$work/build" --target gama-local -j "$jobs" >/dev/null
mv "$work/build/gama-local" "$out_dir/gama-local.tmp"
mv "$out_dir/gama-local.tmp" "$out_dir/gama-local"
rm -rf "$work"
echo "build-gama-local: built $out_dir/gama-local in $(( $(date +%s) - start )) s"
"$out_dir/gama-local" --version 2>&1 | head -n 3 || true
