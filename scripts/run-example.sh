#!/usr/bin/env bash
# Installs the dependencies, builds azt and runs the main job on the bundled
# example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
./build/apps/azt --help
